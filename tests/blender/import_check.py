# Blender cross-check of `labanseg export` (.glb): Blender's own glTF importer must build one
# armature with a bone per skin joint, the skinned bone-shape mesh bound to it, and one action
# per glTF animation; bone heads must sit on the joints, at rest and at sampled keys.
#
# Usage (headless):
#   blender -b --factory-startup --python-exit-code 1 --python tests/blender/import_check.py -- A.glb|DIR [...]
# A folder stands for every .glb in it (sorted); no file at all is a failure.
# Prints, per file, the armature and every action (name, frame range at the scene's rate,
# duration in seconds); exits non-zero on the first failed check.
#
# What is compared: the glTF side is read here from the file itself (JSON chunk + BIN chunk,
# node TRS, LINEAR samplers at their key times), so the check is Blender's importer and
# evaluator against the file. Blender is Z-up: glTF (x, y, z) is Blender (x, -z, y).
# Tolerance 1e-4 m.
#
# Compatibility shim: Debian's Blender 3.4 glTF add-on still uses numpy.bool, which numpy 1.24
# removed; it is aliased to bool before importing (no behaviour change).
import glob
import json
import math
import os
import struct
import sys

import bpy
import numpy

if "bool" not in vars(numpy):
    numpy.bool = bool

TOLERANCE = 1e-4  # metres


def fail(message):
    raise RuntimeError("import_check: FAIL: " + message)


def read_glb(path):
    with open(path, "rb") as f:
        data = f.read()
    magic, version, length = struct.unpack_from("<4sII", data, 0)
    if magic != b"glTF" or version != 2 or length != len(data):
        fail(f"{path}: not a GLB 2 file")
    json_length, json_type = struct.unpack_from("<II", data, 12)
    gltf = json.loads(data[20:20 + json_length])
    bin_start = 20 + json_length
    bin_length, _ = struct.unpack_from("<II", data, bin_start)
    return gltf, data[bin_start + 8:bin_start + 8 + bin_length]


def accessor_floats(gltf, binary, index):
    accessor = gltf["accessors"][index]
    view = gltf["bufferViews"][accessor["bufferView"]]
    width = {"SCALAR": 1, "VEC3": 3, "VEC4": 4, "MAT4": 16}[accessor["type"]]
    start = view.get("byteOffset", 0) + accessor.get("byteOffset", 0)
    values = struct.unpack_from(f"<{accessor['count'] * width}f", binary, start)
    return [values[i:i + width] for i in range(0, len(values), width)]


def quat_mul(a, b):  # (x, y, z, w)
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


def quat_rotate(q, v):
    x, y, z, _ = quat_mul(quat_mul(q, (v[0], v[1], v[2], 0.0)), (-q[0], -q[1], -q[2], q[3]))
    return (x, y, z)


def world_positions(gltf, local):
    """World positions of every node from the scene roots, given local (t, r) per node."""
    out = [None] * len(gltf["nodes"])
    stack = [(n, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0)) for n in gltf["scenes"][0]["nodes"]]
    while stack:
        n, pt, pr = stack.pop()
        t, r = local[n]
        rt = quat_rotate(pr, t)
        wt = (pt[0] + rt[0], pt[1] + rt[1], pt[2] + rt[2])
        wr = quat_mul(pr, r)
        out[n] = wt
        for c in gltf["nodes"][n].get("children", []):
            stack.append((c, wt, wr))
    return out


def rest_locals(gltf):
    return [(tuple(n.get("translation", (0.0, 0.0, 0.0))), tuple(n.get("rotation", (0.0, 0.0, 0.0, 1.0))))
            for n in gltf["nodes"]]


def to_blender(p):
    return (p[0], -p[2], p[1])


def distance(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


def check_file(path):
    gltf, binary = read_glb(path)
    joints = gltf["skins"][0]["joints"]
    names = [gltf["nodes"][j]["name"] for j in joints]
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_scene.gltf(filepath=path)
    scene = bpy.context.scene
    fps = scene.render.fps / scene.render.fps_base

    armatures = [o for o in bpy.data.objects if o.type == "ARMATURE"]
    if len(armatures) != 1:
        fail(f"{path}: {len(armatures)} armatures, expected 1")
    armature = armatures[0]
    bones = armature.data.bones
    print(f"{path}: armature '{armature.name}' with {len(bones)} bones "
          f"(first: {', '.join(b.name for b in list(bones)[:4])}, ...)")
    if len(bones) != len(joints):
        fail(f"{path}: {len(bones)} bones for {len(joints)} skin joints")
    for name in names:
        if name not in bones:
            fail(f"{path}: no bone '{name}'")
    meshes = [o for o in bpy.data.objects if o.type == "MESH"]
    bound = [m for m in meshes if any(mod.type == "ARMATURE" and mod.object == armature for mod in m.modifiers)]
    if len(bound) != 1:
        fail(f"{path}: {len(bound)} meshes bound to the armature, expected 1")
    print(f"  mesh '{bound[0].name}': {len(bound[0].data.vertices)} vertices, "
          f"{len(bound[0].vertex_groups)} vertex groups, armature modifier -> '{armature.name}'")

    # Rest pose: bone heads on the joints' rest world positions.
    rest = world_positions(gltf, rest_locals(gltf))
    worst_rest = 0.0
    for j, name in zip(joints, names):
        head = armature.matrix_world @ bones[name].head_local
        worst_rest = max(worst_rest, distance(tuple(head), to_blender(rest[j])))
    if worst_rest > TOLERANCE:
        fail(f"{path}: rest bone heads are {worst_rest} m from the joints")

    # One action per animation; at three keys of each, pose bone heads on the sampled joints.
    actions = {a.name: a for a in bpy.data.actions}
    worst_pose = 0.0
    for animation in gltf["animations"]:
        name = animation["name"]
        matches = [a for n, a in actions.items() if n == name or n.startswith(name + "_")]
        if len(matches) != 1:
            fail(f"{path}: {len(matches)} actions for animation '{name}' (actions: {sorted(actions)})")
        action = matches[0]
        first, last = action.frame_range
        times = [t[0] for t in accessor_floats(gltf, binary, animation["samplers"][0]["input"])]
        duration = (last - first) / fps
        print(f"  action '{action.name}': frames {first:g}-{last:g} at {fps:g} fps = {duration:.4f} s "
              f"(glTF {times[-1]:.4f} s, {len(times)} keys)")
        if abs(duration - times[-1]) > 1.0 / fps:
            fail(f"{path}: action '{action.name}' lasts {duration} s, the animation {times[-1]} s")
        armature.animation_data.action = action
        channels = [(c["target"]["node"], c["target"]["path"],
                     accessor_floats(gltf, binary, animation["samplers"][c["sampler"]]["output"]))
                    for c in animation["channels"]]
        for k in (0, len(times) // 2, len(times) - 1):
            frame = times[k] * fps
            scene.frame_set(int(math.floor(frame)), subframe=frame - math.floor(frame))
            local = rest_locals(gltf)
            for node, target, values in channels:
                t, r = local[node]
                local[node] = (tuple(values[k]), r) if target == "translation" else (t, tuple(values[k]))
            world = world_positions(gltf, local)
            for j, name in zip(joints, names):
                head = armature.matrix_world @ armature.pose.bones[name].head
                worst_pose = max(worst_pose, distance(tuple(head), to_blender(world[j])))
    print(f"  bone heads vs glTF joints: rest {worst_rest:.2e} m, posed {worst_pose:.2e} m "
          f"(3 keys x {len(gltf['animations'])} actions)")
    if worst_pose > TOLERANCE:
        fail(f"{path}: posed bone heads are {worst_pose} m from the joints")
    extras = scene.get("labanseg")
    if extras is None or "state_machine" not in extras:
        fail(f"{path}: the scene's extras (labanseg.state_machine) did not reach Blender")
    print(f"  scene custom property 'labanseg': state machine with {len(extras['state_machine']['states'])} states")


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    if not argv:
        fail("usage: blender -b --python import_check.py -- FILE.glb [...]")
    files = []
    for arg in argv:
        files += sorted(glob.glob(os.path.join(arg, "*.glb"))) if os.path.isdir(arg) else [arg]
    if not files:
        fail(f"no .glb file in {' '.join(argv)}")
    print(f"import_check: Blender {bpy.app.version_string}")
    for path in files:
        check_file(path)
    print(f"import_check: {len(files)} files: armature, bound mesh and one action per clip imported")


main()
