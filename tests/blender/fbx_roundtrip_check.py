# FBX files written by a tool nobody here wrote, read back by labanseg: Blender imports a BVH,
# exports it as binary FBX twice (metre Y-up and centimetre Z-up), and labanseg's FBX take must
# match labanseg's BVH take of the same file.
#
# Usage (headless):
#   blender -b --factory-startup --python-exit-code 1 --python tests/blender/fbx_roundtrip_check.py -- \
#       --dump DUMP_TOOL --labanseg LABANSEG --out DIR CASE...
#   CASE: NAME=SCALE:FILE.bvh, SCALE the metres per BVH unit labanseg reads (0.01 for a centimetre
#   file, 1 for a metre file); Blender imports with that scale so its scene is in metres.
# Per case and FBX variant it prints the largest world-position difference (mm), frames and
# rates, and the segments of `labanseg segment` (methods lma and pca) on both; fails when positions differ by more
# than 1 mm on any frame and joint, the frame count or rate differ, or a segment boundary moves
# by more than one 30 Hz frame. A missing FILE is skipped with a visible line unless
# LABANSEG_REQUIRE_DATA=1; with nothing checked the exit code is 77 (CTest's skip).
#
# Blender 3.4 writes binary FBX 7.4 only (its exporter has no ASCII mode), so ASCII FBX is
# covered by the hand-made fixtures in tests/fixtures/fbx/ instead.
# Variants: "yup_m": axis_up Y, axis_forward -Z, apply_scale_options FBX_SCALE_UNITS (data in
# metres, UnitScaleFactor 100); "zup_cm": axis_up Z, axis_forward Y, FBX_SCALE_NONE (data in
# centimetres, UnitScaleFactor 1). Every frame is baked (no key simplification), no leaf bones.
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import blender_compat  # noqa: E402,F401  (installs the shims)
from check_common import finish, present  # noqa: E402

import bpy  # noqa: E402

TOLERANCE_MM = 1.0
FRAME30_S = 1.0 / 30.0
# `labanseg segment` methods compared: the default, and pca, which finds segments on the short
# Bandai-Namco clips where lma finds none (4.6 s and 7.1 s).
METHODS = ("lma", "pca")
VARIANTS = {
    "yup_m": dict(axis_up="Y", axis_forward="-Z", apply_scale_options="FBX_SCALE_UNITS"),
    "zup_cm": dict(axis_up="Z", axis_forward="Y", apply_scale_options="FBX_SCALE_NONE"),
}


def fail(message):
    raise RuntimeError("fbx_roundtrip_check: FAIL: " + message)


def run(*command):
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        fail(f"{' '.join(command)} exited {done.returncode}: {done.stderr.strip()}")
    return done.stdout


def export_fbx(bvh, scale, out_base):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    result = bpy.ops.import_anim.bvh(filepath=bvh, global_scale=scale, frame_start=1, use_fps_scale=False,
                                     update_scene_fps=True, update_scene_duration=True, rotate_mode="NATIVE",
                                     axis_forward="-Z", axis_up="Y")
    if "FINISHED" not in result:
        fail(f"{bvh}: Blender's BVH importer did not finish ({result})")
    armature = next(o for o in bpy.context.scene.objects if o.type == "ARMATURE")
    first, last = armature.animation_data.action.frame_range
    bpy.context.scene.frame_start, bpy.context.scene.frame_end = int(first), int(last)
    written = {}
    for variant, axes in VARIANTS.items():
        path = f"{out_base}_{variant}.fbx"
        result = bpy.ops.export_scene.fbx(filepath=path, object_types={"ARMATURE"}, add_leaf_bones=False,
                                          bake_anim=True, bake_anim_use_all_bones=True,
                                          bake_anim_use_nla_strips=False, bake_anim_use_all_actions=False,
                                          bake_anim_force_startend_keying=True, bake_anim_step=1.0,
                                          bake_anim_simplify_factor=0.0, **axes)
        if "FINISHED" not in result:
            fail(f"{bvh}: Blender's FBX exporter did not finish ({result})")
        written[variant] = path
    return written


def compare_positions(bvh_dump, fbx_dump, label):
    if fbx_dump["frame_count"] != bvh_dump["frame_count"]:
        fail(f"{label}: {fbx_dump['frame_count']} frames, the BVH has {bvh_dump['frame_count']}")
    if abs(fbx_dump["fps"] - bvh_dump["fps"]) > 1e-4 * bvh_dump["fps"]:
        fail(f"{label}: {fbx_dump['fps']} fps, the BVH has {bvh_dump['fps']}")
    bvh_index = {j["name"]: i for i, j in enumerate(bvh_dump["joints"])}
    fbx_names = [j["name"] for j in fbx_dump["joints"]]
    missing = [j["name"] for j in bvh_dump["joints"] if j["channels"] and j["name"] not in fbx_names]
    extra = [n for n in fbx_names if n not in bvh_index]
    if missing or extra:
        fail(f"{label}: joints differ: missing {missing}, not in the BVH {extra}")
    nb, nf = len(bvh_dump["joints"]), len(fbx_names)
    pb, pf = bvh_dump["positions"], fbx_dump["positions"]
    worst, where = 0.0, ""
    for f in range(fbx_dump["frame_count"]):
        for jf, name in enumerate(fbx_names):
            a, b = (f * nb + bvh_index[name]) * 3, (f * nf + jf) * 3
            error = sum((pb[a + k] - pf[b + k]) ** 2 for k in range(3)) ** 0.5 * 1000.0
            if error > worst:
                worst, where = error, f"frame {f + 1}, joint '{name}'"
    print(f"fbx_roundtrip_check: {label}: {fbx_dump['frame_count']} frames at {fbx_dump['fps']:.6g} fps "
          f"(BVH {bvh_dump['fps']:.6g}), {nf} joints, max difference {worst:.4f} mm at {where}")
    if worst > TOLERANCE_MM:
        fail(f"{label}: world positions differ by {worst:.3f} mm at {where} (tolerance {TOLERANCE_MM} mm)")
    return worst


def segments(labanseg, take, method, out):
    run(labanseg, "segment", take, "--method", method, "--out", out, "--threads", "1")
    with open(out) as f:
        return json.load(f)["segments"]


def compare_segments(reference, other, label):
    if len(reference) != len(other):
        fail(f"{label}: {len(other)} segments, the BVH gives {len(reference)}")
    worst = 0.0
    for a, b in zip(reference, other):
        worst = max(worst, abs(a["start_s"] - b["start_s"]), abs(a["end_s"] - b["end_s"]))
    print(f"fbx_roundtrip_check: {label}: {len(other)} segments as on the BVH, boundaries within "
          f"{worst * 1000:.1f} ms")
    if worst > FRAME30_S + 1e-6:
        fail(f"{label}: a segment boundary moved by {worst:.4f} s (more than one 30 Hz frame)")


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    options, cases = {}, []
    while argv:
        arg = argv.pop(0)
        if arg in ("--dump", "--labanseg", "--out"):
            options[arg] = argv.pop(0)
        else:
            cases.append(arg)
    if len(options) != 3 or not cases:
        fail("usage: ... -- --dump DUMP --labanseg LABANSEG --out DIR NAME=SCALE:FILE.bvh ...")
    os.makedirs(options["--out"], exist_ok=True)
    checked = 0
    for case in cases:
        name, rest = case.split("=", 1)
        scale, bvh = rest.split(":", 1)
        if not present("fbx_roundtrip_check", bvh, fail):
            continue
        base = os.path.join(options["--out"], name)
        written = export_fbx(bvh, float(scale), base)
        bvh_dump = json.loads(run(options["--dump"], bvh))
        reference = {m: segments(options["--labanseg"], bvh, m, f"{base}_bvh.{m}.json") for m in METHODS}
        for variant, fbx in written.items():
            label = f"{name} {variant} ({os.path.getsize(fbx)} bytes)"
            compare_positions(bvh_dump, json.loads(run(options["--dump"], fbx)), label)
            for m in METHODS:
                compare_segments(reference[m], segments(options["--labanseg"], fbx, m, f"{base}_{variant}.{m}.json"),
                                 f"{label} {m}")
        checked += 1
    finish("fbx_roundtrip_check", checked, f"{checked} take(s): Blender's FBX exports read as the BVH takes")


main()
