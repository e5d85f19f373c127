// What every check here starts with: failing with the check's name, reading `--key value`
// arguments, installing the pinned npm packages when they are missing (`npm ci`; package-lock.json
// pins them), and running a labanseg tool.
import { spawnSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

export const here = path.dirname(fileURLToPath(import.meta.url));

// A fail(message) that prints "NAME: FAIL: message" and exits 1.
export function failer(name) {
  return (message) => {
    console.error(`${name}: FAIL: ${message}`);
    process.exit(1);
  };
}

// `--key value` pairs of argv; fails naming `usage` when one of `required` is missing.
export function parseArgs(argv, required, usage, fail) {
  const args = {};
  for (let i = 0; i < argv.length; i += 2) {
    if (!argv[i].startsWith('--') || i + 1 >= argv.length) fail(`bad arguments: ${argv.join(' ')}`);
    args[argv[i].slice(2)] = argv[i + 1];
  }
  for (const key of required) {
    if (!args[key]) fail(`missing --${key} (usage: ${usage})`);
  }
  return args;
}

// Runs `npm ci` here when node_modules lacks one of `packages`; fails when that install fails.
export function ensurePackages(name, packages, fail) {
  const have = (p) => existsSync(path.join(here, 'node_modules', p, 'package.json'));
  if (packages.every(have)) return;
  console.log(`${name}: ${here}/node_modules lacks ${packages.join(' or ')}: running npm ci`);
  const npm = process.platform === 'win32' ? 'npm.cmd' : 'npm';
  const r = spawnSync(npm, ['ci', '--no-audit', '--no-fund'], { cwd: here, stdio: 'inherit' });
  if (r.error || r.status !== 0) {
    fail(`"npm ci" failed in ${here} (${r.error ? r.error.message : `exit code ${r.status}`}); ` +
         'run "npm ci" in tests/js where the npm registry can be reached');
  }
}

// Runs `tool args...` and returns its standard output; fails when it cannot run or exits non-zero.
export function run(tool, args, fail) {
  const r = spawnSync(tool, args, { maxBuffer: 1 << 30, encoding: 'utf8' });
  if (r.error) fail(`cannot run ${tool}: ${r.error.message}`);
  if (r.status !== 0) fail(`${tool} ${args.join(' ')} exited ${r.status}: ${r.stderr.trim()}`);
  return r.stdout;
}
