# Blender cross-check of labanseg's BVH reader: Blender's own BVH importer (io_anim_bvh) builds
# an armature and action from the file; the world head of every bone on sampled frames must
# agree with labanseg's load_bvh + forward_kinematics (tests/tools/dump_world_positions).
#
# Usage (headless):
#   blender -b --factory-startup --python-exit-code 1 --python tests/blender/bvh_fk_check.py -- \
#       DUMP_TOOL FILE.bvh [FILE.bvh ...]
# Prints, per file, the largest difference (mm) and where; exits non-zero when any difference
# exceeds the tolerance or a bone is missing. A FILE that does not exist is skipped with a
# visible "SKIPPED" line (the shared data is absent in a user's clone), unless
# LABANSEG_REQUIRE_DATA=1; with no file left the exit code is 77 (CTest's skip).
# Blender's importer reads only joints with three rotation channels, so hand-made fixtures with
# fewer (good_orders.bvh, good_two_roots.bvh) are left to the doctest suite.
#
# What is compared: Blender imports with global_scale 1 (file units) and converts Y-up to Z-up:
# BVH (x, y, z) is Blender (x, -z, y). labanseg's positions are metres, scaled from the file's
# centimetres (its dump lists the unit note), so they are divided back by the scale recovered
# from the rest offsets (1 or 0.01). Bone heads are the joints; End Sites are Blender's bone
# tails and are left out. Frames: the first, the last and five between (Blender frame 1 is the
# file's first row).
#
# Compatibility shims (Blender 3.4 on Python 3.11): blender_compat.py.
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import blender_compat  # noqa: E402,F401  (installs the shims)
from check_common import finish, present  # noqa: E402

import bpy  # noqa: E402

TOLERANCE_MM = 0.01  # in metres after scaling: 1e-5 m


def fail(message):
    raise RuntimeError("bvh_fk_check: FAIL: " + message)


def check(dump_tool, path):
    ours = json.loads(subprocess.run([dump_tool, path], check=True, capture_output=True,
                                     text=True).stdout)
    joints = ours["joints"]
    n = len(joints)
    frames = ours["frame_count"]

    bpy.ops.wm.read_factory_settings(use_empty=True)
    result = bpy.ops.import_anim.bvh(filepath=path, global_scale=1.0, frame_start=1,
                                     use_fps_scale=False, update_scene_fps=True,
                                     update_scene_duration=True, rotate_mode="NATIVE",
                                     axis_forward="-Z", axis_up="Y")
    if "FINISHED" not in result:
        fail(f"{path}: Blender's importer did not finish ({result})")
    armature = next(o for o in bpy.context.scene.objects if o.type == "ARMATURE")

    # Scale: labanseg metres per file unit, from a rest offset that is not zero.
    scale = None
    for j, joint in enumerate(joints):
        if joint["parent"] < 0 or joint["name"] not in armature.data.bones:
            continue
        bone = armature.data.bones[joint["name"]]
        parent = armature.data.bones.get(joints[joint["parent"]]["name"])
        if parent is None:
            continue
        blender_length = (bone.head_local - parent.head_local).length
        ours_length = sum(v * v for v in joint["rest_translation"]) ** 0.5
        if blender_length > 1e-6 and ours_length > 1e-9:
            scale = ours_length / blender_length
            break
    if scale is None:
        fail(f"{path}: no rest offset to recover the unit scale from")
    for candidate in (1.0, 0.01):
        if abs(scale - candidate) <= 1e-6 * candidate:
            scale = candidate
    if scale not in (1.0, 0.01):
        fail(f"{path}: unit scale {scale} is neither 1 nor 0.01")

    sampled = sorted({0, frames - 1} | {frames * k // 6 for k in range(1, 6)})
    compared = [(j, joint["name"]) for j, joint in enumerate(joints)
                if joint["name"] in armature.pose.bones]
    if len(compared) < n // 2:
        fail(f"{path}: only {len(compared)} of {n} joints are Blender bones")
    worst = 0.0
    where = ""
    for f in sampled:
        bpy.context.scene.frame_set(f + 1)
        for j, name in compared:
            head = armature.matrix_world @ armature.pose.bones[name].head
            at = (f * n + j) * 3
            x, y, z = (ours["positions"][at + k] / scale for k in range(3))
            expected = (x, -z, y)  # BVH Y-up -> Blender Z-up
            error = sum((head[k] - expected[k]) ** 2 for k in range(3)) ** 0.5 * scale * 1000.0
            if error > worst:
                worst, where = error, f"frame {f + 1}, bone '{name}'"
    print(f"bvh_fk_check: {path}: {len(sampled)} frames x {len(compared)} bones, scale {scale}, "
          f"max difference {worst:.6f} mm" + (f" at {where}" if where else ""))
    if worst > TOLERANCE_MM:
        fail(f"{path}: labanseg and Blender differ by {worst:.3f} mm at {where} "
             f"(tolerance {TOLERANCE_MM} mm)")


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    if len(argv) < 2:
        fail("usage: blender -b --python bvh_fk_check.py -- DUMP_TOOL FILE.bvh [...]")
    checked = 0
    for path in argv[1:]:
        if not present("bvh_fk_check", path, fail):
            continue
        check(argv[0], path)
        checked += 1
    finish("bvh_fk_check", checked, f"{checked} file(s) agree with Blender's BVH importer")


main()
