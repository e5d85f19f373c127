// Independent forward-kinematics check of labanseg's BVH reader against three.js' BVHLoader.
//
// For each BVH file: three.js parses it (bones + AnimationClip); on every frame each bone's
// position and quaternion are set from the clip's tracks at that frame and the world position
// of every bone is read back (updateMatrixWorld, getWorldPosition). labanseg's positions come
// from tests/tools/dump_world_positions (load_bvh + forward_kinematics, metres). Joints are
// matched by name; three.js names every End Site "ENDSITE", ours is "<parent>_end", so End
// Sites are matched through their parent. labanseg may have scaled centimetres to metres: the
// scale is recovered from the rest offsets and must be exactly 1 or 0.01.
// Position channels: three.js ADDS them to the OFFSET; labanseg (like Blender, checked by
// tests/blender/bvh_fk_check.py) takes them as the joint's translation, REPLACING the OFFSET,
// except for a non-root joint whose position channels are 0 on every frame (it keeps its
// OFFSET). The check applies that rule to three.js' tracks (track - OFFSET = the channels), so
// three.js still parses the file independently and the rule is stated once, here.
// Passes when every compared position agrees within 1e-4 of the skeleton's size (the diagonal
// of its rest pose's bounding box). Prints the largest error seen.
//
// Usage: node check_bvh_fk.mjs --dump DUMP_TOOL --data SHARED_DATA_DIR --fixtures BVH_FIXTURES
// When node_modules/three is missing here, runs `npm ci` first (package-lock.json pins three);
// if that fails, the check fails. Under LABANSEG_REQUIRE_DATA=1 a missing data folder fails too.
import { existsSync, readFileSync } from 'node:fs';
import path from 'node:path';

import { ensurePackages, failer, parseArgs, run } from './check_common.mjs';

const kRelativeTolerance = 1e-4;

// Real clips: the 60 fps one, the largest (a walk whose root travels), and one per other action.
const kDataClips = [
  'perform-effort/Pointing_0_0_0_0.bvh',
  'perform-effort/walking_-1_-1_-1_0.bvh',
  'perform-effort/Picking_-1_-1_-1_0.bvh',
  'perform-effort/throwing_1_0_1_1.bvh',
  'perform-effort/waving_1_-1_-1_0.bvh',
];
// Hand-made single-root fixtures (three.js reads one ROOT only, so good_two_roots.bvh is left out).
const kFixtures = ['good_chain.bvh', 'good_orders.bvh', 'good_six_channel_child.bvh',
  'good_crlf_tabs_sci.bvh'];

const fail = failer('check_bvh_fk');

async function loadThree() {
  ensurePackages('check_bvh_fk', ['three'], fail);
  const THREE = await import('three');
  const { BVHLoader } = await import('three/examples/jsm/loaders/BVHLoader.js');
  return { THREE, BVHLoader };
}

function runDump(tool, file) {
  return JSON.parse(run(tool, [file], fail));
}

// Three.js bone -> the name labanseg gives it ("ENDSITE" children become "<parent>_end", then
// "<parent>_end_2", ... in file order, as the reader names them).
function labansegNames(bones) {
  const names = new Map();
  for (const bone of bones) {
    if (bone.name !== 'ENDSITE') {
      names.set(bone, bone.name);
      continue;
    }
    const base = `${bone.parent.name}_end`;
    const taken = new Set(names.values());
    let name = base;
    for (let k = 2; taken.has(name); ++k) name = `${base}_${k}`;
    names.set(bone, name);
  }
  return names;
}

function checkClip(THREE, BVHLoader, tool, file) {
  const label = path.basename(file);
  const { skeleton, clip } = new BVHLoader().parse(readFileSync(file, 'utf8'));
  const ours = runDump(tool, file);
  const n = ours.joints.length;
  const ourIndex = new Map(ours.joints.map((j, i) => [j.name, i]));
  const bones = skeleton.bones;
  const root = bones[0];
  const names = labansegNames(bones);

  // Pairs (three.js bone, our joint index); every joint on both sides must find its partner.
  const pairs = [];
  for (const bone of bones) {
    const j = ourIndex.get(names.get(bone));
    if (j === undefined) fail(`${label}: three.js bone '${names.get(bone)}' has no labanseg joint`);
    pairs.push([bone, j]);
  }
  const matched = new Set(pairs.map(([, j]) => j));
  for (let j = 0; j < n; ++j) {
    const joint = ours.joints[j];
    if (matched.has(j)) continue;
    if (joint.channels === 0 && joint.name.endsWith('_end')) continue;  // End Site three.js lacks
    fail(`${label}: labanseg joint '${joint.name}' has no three.js bone`);
  }

  // Unit scale (ours = three.js * scale) from the rest offsets, which must agree joint by joint.
  let ourLength = 0;
  let threeLength = 0;
  for (const [bone, j] of pairs) {
    ourLength += Math.hypot(...ours.joints[j].rest_translation);
    threeLength += bone.position.length();
  }
  const scale = threeLength > 0 ? ourLength / threeLength : 1;
  if (!(Math.abs(scale - 1) < 1e-9 || Math.abs(scale - 0.01) < 1e-11)) {
    fail(`${label}: labanseg lengths are ${scale} times three.js', expected 1 (metres) or 0.01 (cm)`);
  }
  // Skeleton size: diagonal of the rest pose's bounding box, in the file's units.
  root.updateMatrixWorld(true);
  const box = new THREE.Box3();
  const p = new THREE.Vector3();
  for (const bone of bones) box.expandByPoint(bone.getWorldPosition(p));
  const size = box.getSize(new THREE.Vector3()).length();
  const tolerance = kRelativeTolerance * size;
  for (const [bone, j] of pairs) {
    const rest = new THREE.Vector3(...ours.joints[j].rest_translation).divideScalar(scale);
    if (rest.distanceTo(bone.position) > tolerance) {
      fail(`${label}: rest offset of '${names.get(bone)}' differs: labanseg ` +
           `${rest.toArray()} vs three.js ${bone.position.toArray()}`);
    }
  }

  // The clip's tracks, per bone.
  const tracks = new Map(clip.tracks.map((t) => [t.name, t]));
  const animated = [];
  for (const bone of bones) {
    if (bone.name === 'ENDSITE') continue;
    const position = tracks.get(`${bone.name}.position`);
    const quaternion = tracks.get(`${bone.name}.quaternion`);
    if (!position || !quaternion) fail(`${label}: no tracks for bone '${bone.name}'`);
    if (position.times.length !== ours.frame_count) {
      fail(`${label}: three.js has ${position.times.length} frames, labanseg ${ours.frame_count}`);
    }
    // The rule above: subtract the OFFSET from a joint's track when its channels replace it.
    const joint = ours.joints[ourIndex.get(names.get(bone))];
    const offset = bone.position.clone();
    let replace = false;
    if (joint.position_channels) {
      replace = joint.parent < 0;
      for (let k = 0; k < position.values.length && !replace; ++k) {
        const o = offset.getComponent(k % 3);  // tracks are float32: compare within 1e-6
        replace = Math.abs(position.values[k] - o) > 1e-6 * Math.max(1, Math.abs(o));
      }
    }
    animated.push({ bone, position, quaternion, offset: replace ? offset : null });
  }
  const times = animated[0].position.times;
  for (let f = 0; f < ours.frame_count; ++f) {
    // Track keys are at f * Frame Time; labanseg's rate may be snapped to a whole number.
    if (Math.abs(times[f] - f / ours.fps) > 1e-4 * Math.max(1, f / ours.fps)) {
      fail(`${label}: three.js key ${f} is at ${times[f]} s, labanseg expects ${f / ours.fps} s`);
    }
  }

  let maxError = 0;
  let worst = '';
  const q = new THREE.Vector3();
  for (let f = 0; f < ours.frame_count; ++f) {
    for (const { bone, position, quaternion, offset } of animated) {
      bone.position.fromArray(position.values, f * 3);
      if (offset) bone.position.sub(offset);
      bone.quaternion.fromArray(quaternion.values, f * 4);
    }
    root.updateMatrixWorld(true);
    for (const [bone, j] of pairs) {
      bone.getWorldPosition(p);
      const at = (f * n + j) * 3;
      q.set(ours.positions[at], ours.positions[at + 1], ours.positions[at + 2]).divideScalar(scale);
      const error = p.distanceTo(q);
      if (!(error <= maxError)) {
        maxError = error;
        worst = `frame ${f + 1}, joint '${names.get(bone)}'`;
      }
    }
  }
  const summary = `${label}: ${ours.frame_count} frames at ${ours.fps} fps, ${pairs.length} of ` +
      `${n} joints compared, scale ${scale}, size ${size.toPrecision(4)} file units, max error ` +
      `${maxError.toExponential(2)} (${(maxError / size).toExponential(2)} of size) at ${worst}`;
  if (!(maxError <= tolerance)) {
    fail(`${summary}: over the tolerance ${tolerance.toExponential(2)}`);
  }
  console.log(`ok   ${summary}`);
  return { compared: pairs.length * ours.frame_count, relative: maxError / size };
}

const args = parseArgs(process.argv.slice(2), ['dump', 'data', 'fixtures'],
                       '--dump TOOL --data DIR --fixtures DIR', fail);
const { THREE, BVHLoader } = await loadThree();
const files = kFixtures.map((name) => path.join(args.fixtures, name));
if (existsSync(args.data)) {
  files.push(...kDataClips.map((name) => path.join(args.data, name)));
} else if (process.env.LABANSEG_REQUIRE_DATA === '1') {
  fail(`shared data is required (LABANSEG_REQUIRE_DATA=1) but missing: ${args.data}`);
} else {
  console.log(`SKIPPED (no shared data at ${args.data}): the perform-effort clips`);
}
let compared = 0;
let worstRelative = 0;
for (const file of files) {
  if (!existsSync(file)) fail(`missing input ${file}`);
  const r = checkClip(THREE, BVHLoader, args.dump, file);
  compared += r.compared;
  worstRelative = Math.max(worstRelative, r.relative);
}
console.log(`check_bvh_fk: three.js ${THREE.REVISION}: ${files.length} files, ${compared} joint ` +
            `positions agree; max error ${worstRelative.toExponential(2)} of the skeleton size ` +
            `(tolerance ${kRelativeTolerance})`);
