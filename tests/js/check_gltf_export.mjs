// Independent checks of `labanseg export` with tools nobody here wrote: the Khronos glTF
// validator (npm gltf-validator) and three.js (npm three, GLTFLoader.parse in Node).
//
// Three exports, each made here by the real CLI from a segments file this script writes:
//   - the synthetic sample take (assets/takes/sample.bvh), one clip per true span of
//     assets/takes/sample.truth.csv, named "<label>_<id>" through a --names text file, with the
//     state machine also written as a --sidecar JSON;
//   - CMU 86_01 (ASF/AMC, 120 fps): four motion spans of 86_01.motions.csv, three of them kept
//     with --accept, default names;
//   - a PERFORM Effort clip (BVH): the whole clip as one segment, named through a JSON names file;
//   - the sample take again, its true spans typed by label (motion types), exported with one
//     state per type (--states types --order random): each clip's extras carry its type and
//     variation, each type's state lists its clips as variations.
// The segments carry made-up Effort outputs (test inputs, checked to come back unchanged).
// For each .glb:
//   - the validator must report 0 errors and 0 warnings (infos and hints are printed);
//   - three.js must load it, list the expected animation names with durations within one
//     frame, find one SkinnedMesh whose skeleton binds at the rest pose (bone world matrix x
//     bone inverse = identity), expose the extras as userData (source frames, Effort elements,
//     the scene's state machine, equal to the sidecar), and, playing every clip with an
//     AnimationMixer at every source frame, put every bone within 1e-4 m of labanseg's own
//     forward kinematics of the take (tests/tools/dump_world_positions).
//
// Usage: node check_gltf_export.mjs --labanseg BIN --dump DUMP_TOOL --data SHARED_DATA_DIR
//                                   --source REPO_DIR --out SCRATCH_DIR
// When node_modules lacks three or gltf-validator, runs `npm ci` here first (package-lock.json
// pins both); if that fails, the check fails. Under LABANSEG_REQUIRE_DATA=1 a missing data
// folder fails too (otherwise the two real takes are skipped with a visible line).
import { existsSync, mkdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import path from 'node:path';

import { ensurePackages, failer, parseArgs, run as runTool } from './check_common.mjs';

const kPositionTolerance = 1e-4;  // metres

const fail = failer('check_gltf_export');

async function loadModules() {
  ensurePackages('check_gltf_export', ['three', 'gltf-validator'], fail);
  const THREE = await import('three');
  const { GLTFLoader } = await import('three/examples/jsm/loaders/GLTFLoader.js');
  const validator = (await import('gltf-validator')).default;
  return { THREE, GLTFLoader, validator };
}

const run = (tool, args) => runTool(tool, args, fail);

// Made-up Effort outputs for segment `id`: the winner of factor f is element (id + f) % 3.
const kFactors = ['space', 'time', 'weight', 'flow'];
const kElements = {
  space: ['indirect', 'neutral', 'direct'], time: ['sustained', 'neutral', 'sudden'],
  weight: ['light', 'neutral', 'strong'], flow: ['free', 'neutral', 'bound'],
};
function effortOf(id) {
  const effort = {};
  kFactors.forEach((f, k) => {
    effort[f] = [0, 1, 2].map((e) => (e === (id + k) % 3 ? 0.75 : 0.125));
  });
  return effort;
}

// A segments file (the CLI's format) for spans [{start, end, limb}] in 1-based native frames.
function segmentsFile(take, fps, frames, spans) {
  return {
    format: 'labanseg-segments', version: 1, take, native_fps: fps, native_frames: frames,
    classifier_fps: 30, method: 'truth', parameters: {},
    segments: spans.map((s, i) => ({
      id: i + 1, start_frame: s.start, end_frame: s.end, start_s: (s.start - 1) / fps,
      end_s: (s.end - 1) / fps, confidence: 0.5, limb: s.limb, effort: effortOf(i + 1),
      ...(s.type === undefined ? {} : { type: s.type, type_similarity: 1 }),
    })),
  };
}

function limbOf(arm) {
  return arm === 'left' || arm === 'right' ? `${arm}_arm` : arm;
}

function readCsv(file) {
  const [header, ...rows] = readFileSync(file, 'utf8').trim().split(/\r?\n/);
  const names = header.split(',');
  return rows.map((row) => Object.fromEntries(row.split(',').map((v, i) => [names[i], v])));
}

function pad2(n) {
  return String(n).padStart(2, '0');
}

// The three cases: take, segments, CLI options and what the .glb must then hold.
function makeCases(args) {
  const out = args.out;
  const cases = [];
  {
    const take = path.join(args.source, 'assets/takes/sample.bvh');
    const truth = readCsv(path.join(args.source, 'assets/takes/sample.truth.csv'));
    const spans = truth.map((r) => ({ start: +r.start_frame, end: +r.end_frame, limb: limbOf(r.arm) }));
    const names = truth.map((r, i) => `${r.label}_${pad2(i + 1)}`);
    writeFileSync(path.join(out, 'sample.names.txt'),
                  `# id name\n${names.map((n, i) => `${i + 1} ${n}`).join('\n')}\n`);
    cases.push({
      label: 'sample.bvh', take, fps: 30, frames: 1549, spans, ids: spans.map((_, i) => i + 1), names,
      options: ['--names', path.join(out, 'sample.names.txt'), '--sidecar', path.join(out, 'sample.state_machine.json')],
      sidecar: path.join(out, 'sample.state_machine.json'),
    });
    // Motion types: the labels in order of first appearance are types 0, 1, ...
    const labels = [...new Set(truth.map((r) => r.label))];
    const typed = spans.map((s, i) => ({ ...s, type: labels.indexOf(truth[i].label) }));
    cases.push({
      label: 'sample.bvh (one state per type)', stem: 'sample_types', take, fps: 30, frames: 1549, spans: typed,
      ids: typed.map((_, i) => i + 1), names, states: 'types',
      options: ['--names', path.join(out, 'sample.names.txt'), '--states', 'types', '--order', 'random',
                '--sidecar', path.join(out, 'sample_types.state_machine.json')],
      sidecar: path.join(out, 'sample_types.state_machine.json'),
    });
  }
  if (existsSync(args.data)) {
    // The punch and three kicks of 86_01.motions.csv; the second kick is left out by --accept.
    const spans = [{ start: 2000, end: 2502, limb: 'both' }, { start: 3196, end: 3496, limb: 'right_leg' },
      { start: 3522, end: 3771, limb: 'right_leg' }, { start: 3805, end: 4070, limb: 'right_leg' }];
    cases.push({
      label: '86_01.amc', take: path.join(args.data, 'cmu86/86_01.amc'), fps: 120, frames: 4579, spans,
      ids: [1, 2, 4], names: ['both_01', 'right_leg_02', 'right_leg_04'], options: ['--accept', '1,4,2'],
    });
    const clip = path.join(args.data, 'perform-effort/throwing_1_0_1_1.bvh');
    const frames = JSON.parse(run(args.dump, [clip])).frame_count;
    writeFileSync(path.join(out, 'throwing.names.json'), JSON.stringify({ 1: 'throw_strong' }));
    cases.push({
      label: 'throwing_1_0_1_1.bvh', take: clip, fps: 30, frames, spans: [{ start: 1, end: frames, limb: 'right_arm' }],
      ids: [1], names: ['throw_strong'], options: ['--names', path.join(out, 'throwing.names.json')],
    });
  } else if (process.env.LABANSEG_REQUIRE_DATA === '1') {
    fail(`shared data is required (LABANSEG_REQUIRE_DATA=1) but missing: ${args.data}`);
  } else {
    console.log(`SKIPPED (no shared data at ${args.data}): 86_01.amc and the perform-effort clip`);
  }
  return cases;
}

async function validate(validator, label, bytes) {
  const report = await validator.validateBytes(new Uint8Array(bytes), { maxIssues: 200 });
  const i = report.issues;
  console.log(`validator ${report.validatorVersion}: ${label}: ${i.numErrors} errors, ${i.numWarnings} ` +
              `warnings, ${i.numInfos} infos, ${i.numHints} hints`);
  for (const m of i.messages) console.log(`  ${['error', 'warning', 'info', 'hint'][m.severity]} ${m.code} ${m.pointer ?? ''}: ${m.message}`);
  if (i.numErrors !== 0 || i.numWarnings !== 0) fail(`${label}: the validator reports errors or warnings`);
}

function parseGltf(GLTFLoader, bytes) {
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  return new Promise((resolve, reject) => new GLTFLoader().parse(buffer, '', resolve, reject));
}

function close(a, b, tolerance) {
  return Math.abs(a - b) <= tolerance;
}

function checkThree(THREE, gltf, c, ours, sidecar) {
  const { label, fps } = c;
  // Animations: names and durations in clip (take) order.
  const got = gltf.animations.map((a) => `${a.name} ${a.duration.toFixed(4)} s`);
  console.log(`three.js ${THREE.REVISION}: ${label}: ${gltf.animations.length} animations: ${got.join(', ')}`);
  if (gltf.animations.length !== c.ids.length) fail(`${label}: ${gltf.animations.length} animations, expected ${c.ids.length}`);
  c.ids.forEach((id, k) => {
    const clip = gltf.animations[k];
    const span = c.spans[id - 1];
    const duration = (span.end - span.start) / fps;
    if (clip.name !== c.names[k]) fail(`${label}: animation ${k} is '${clip.name}', expected '${c.names[k]}'`);
    if (!close(clip.duration, duration, 1 / fps)) {
      fail(`${label}: '${clip.name}' lasts ${clip.duration} s, expected ${duration} s (within one frame)`);
    }
    const x = clip.userData.labanseg;
    if (!x || x.source_frames[0] !== span.start || x.source_frames[1] !== span.end || x.segment_id !== id ||
        x.source_take !== path.basename(c.take) || x.limb !== span.limb) {
      fail(`${label}: '${clip.name}' extras ${JSON.stringify(x)} do not describe segment ${id}`);
    }
    if (span.type !== undefined) {
      const variation = c.spans.slice(0, id - 1).filter((o) => o.type === span.type).length;
      if (x.type !== span.type || x.variation !== variation) {
        fail(`${label}: '${clip.name}' extras type ${x.type} variation ${x.variation}, expected ${span.type} ${variation}`);
      }
    } else if (x.type !== undefined || x.variation !== undefined) {
      fail(`${label}: '${clip.name}' has a type in its extras but its segment has none`);
    }
    const effort = effortOf(id);
    for (const f of kFactors) {
      if (JSON.stringify(x.effort[f]) !== JSON.stringify(effort[f])) fail(`${label}: '${clip.name}' effort.${f} changed`);
      const winner = kElements[f][effort[f].indexOf(0.75)];
      if (x.elements[f] !== winner) fail(`${label}: '${clip.name}' elements.${f} is ${x.elements[f]}, expected ${winner}`);
    }
  });
  // State machine on the scene: one state per clip, chained on end (or one state per type, its
  // clips the variations in take order); equal to the sidecar.
  const machine = gltf.scene.userData.labanseg?.state_machine;
  if (c.states === 'types') {
    const types = [...new Set(c.spans.map((s) => s.type))];
    const expected = types.map((t) => c.spans.flatMap((s, k) => (s.type === t ? [k] : [])));
    const got = machine?.states?.map((s) => s.variations);
    if (JSON.stringify(got) !== JSON.stringify(expected) || machine.states.some((s, k) => s.type !== types[k] ||
        s.order !== 'random' || s.clip !== expected[k][0])) {
      fail(`${label}: scene state machine ${JSON.stringify(machine)} is not one state per type`);
    }
    console.log(`ok   ${label}: ${machine.states.length} states of ${c.spans.length} clips: ` +
                machine.states.map((s) => `${s.name} x${s.variations.length}`).join(', '));
  } else if (!machine || machine.states.map((s) => s.name).join() !== c.names.join() ||
      machine.transitions.length !== c.names.length - 1 || machine.initial !== c.names[0]) {
    fail(`${label}: scene state machine ${JSON.stringify(machine)} is not the default chain`);
  }
  if (sidecar && JSON.stringify(sidecar) !== JSON.stringify(machine)) fail(`${label}: the sidecar differs from the scene's state machine`);

  // The armature: one SkinnedMesh; its bones bind at the rest pose.
  const skinned = [];
  gltf.scene.traverse((o) => { if (o.isSkinnedMesh) skinned.push(o); });
  if (skinned.length !== 1) fail(`${label}: ${skinned.length} skinned meshes, expected 1`);
  const { skeleton } = skinned[0];
  const n = ours.joints.length;
  if (skeleton.bones.length !== n) fail(`${label}: skeleton has ${skeleton.bones.length} bones, take ${n} joints`);
  gltf.scene.updateMatrixWorld(true);
  const m = new THREE.Matrix4();
  let bindError = 0;
  skeleton.bones.forEach((bone, j) => {
    m.multiplyMatrices(bone.matrixWorld, skeleton.boneInverses[j]);
    const identity = new THREE.Matrix4().elements;
    m.elements.forEach((v, k) => { bindError = Math.max(bindError, Math.abs(v - identity[k])); });
  });
  if (!(bindError < 1e-4)) fail(`${label}: bone world x bone inverse differs from identity by ${bindError}`);

  // Play every clip at every source frame; compare bone world positions with labanseg's FK.
  const bones = ours.joints.map((joint) => {
    const bone = gltf.scene.getObjectByName(THREE.PropertyBinding.sanitizeNodeName(joint.name));
    if (!bone || !bone.isBone) fail(`${label}: no bone for joint '${joint.name}'`);
    return bone;
  });
  let worst = 0;
  let where = '';
  const p = new THREE.Vector3();
  let compared = 0;
  c.ids.forEach((id, k) => {
    const span = c.spans[id - 1];
    const mixer = new THREE.AnimationMixer(gltf.scene);
    const action = mixer.clipAction(gltf.animations[k]);
    action.setLoop(THREE.LoopOnce, 1);
    action.clampWhenFinished = true;
    action.play();
    for (let f = span.start - 1; f < span.end; ++f) {
      mixer.setTime((f - (span.start - 1)) / fps);
      gltf.scene.updateMatrixWorld(true);
      bones.forEach((bone, j) => {
        bone.getWorldPosition(p);
        const at = (f * n + j) * 3;
        const e = Math.hypot(p.x - ours.positions[at], p.y - ours.positions[at + 1], p.z - ours.positions[at + 2]);
        if (!(e <= worst)) {
          worst = e;
          where = `'${gltf.animations[k].name}' frame ${f + 1} joint '${ours.joints[j].name}'`;
        }
        ++compared;
      });
    }
    mixer.stopAllAction();
    mixer.uncacheRoot(gltf.scene);
  });
  const summary = `${label}: ${compared} bone positions played by AnimationMixer, max error ` +
                  `${worst.toExponential(2)} m at ${where}; bind pose error ${bindError.toExponential(2)}`;
  if (!(worst <= kPositionTolerance)) fail(`${summary}: over ${kPositionTolerance} m`);
  console.log(`ok   ${summary}`);
}

const args = parseArgs(process.argv.slice(2), ['labanseg', 'dump', 'data', 'source', 'out'],
                       '--labanseg BIN --dump TOOL --data DIR --source DIR --out DIR', fail);
const { THREE, GLTFLoader, validator } = await loadModules();
rmSync(args.out, { recursive: true, force: true });
mkdirSync(args.out, { recursive: true });
const cases = makeCases(args);
for (const c of cases) {
  const stem = c.stem ?? path.basename(c.take).replace(/\.[^.]+$/, '');
  const segments = path.join(args.out, `${stem}.segments.json`);
  writeFileSync(segments, JSON.stringify(segmentsFile(c.take, c.fps, c.frames, c.spans), null, 1));
  const glb = path.join(args.out, `${stem}.glb`);
  const printed = run(args.labanseg, ['export', c.take, '--segments', segments, ...c.options, '--out', glb]);
  console.log(printed.split('\n')[0]);
  const bytes = readFileSync(glb);
  await validate(validator, c.label, bytes);
  const gltf = await parseGltf(GLTFLoader, bytes);
  const sidecar = c.sidecar ? JSON.parse(readFileSync(c.sidecar, 'utf8')) : null;
  checkThree(THREE, gltf, c, JSON.parse(run(args.dump, [c.take])), sidecar);
}
console.log(`check_gltf_export: ${cases.length} exports: 0 validator errors or warnings; three.js loads ` +
            'every animation with the expected name and duration and plays it onto the take\'s joints');
