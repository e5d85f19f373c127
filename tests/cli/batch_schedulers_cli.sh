#!/usr/bin/env bash
# The scheduler files docs/batch.md gives run as written: docs/batch/slurm_array.sh as three
# array tasks (the environment Slurm gives them, --array=1-3) and the command of
# docs/batch/indexed_job.yaml as three pods (JOB_COMPLETION_INDEX 0-2, its `completions` set to
# 3, /data mapped to a scratch folder), each followed by `labanseg batch --merge`: both give
# every take of the library exactly once, with the same merged summary as one unsharded run.
# Usage: bash batch_schedulers_cli.sh LABANSEG_BIN DATA_DIR
set -uo pipefail
source "$(dirname "$0")/lib/cli_test_lib.sh"
mkdir -p "$tmp/data/cmu"
for i in 1 2 3 4 5; do cp "$root/assets/takes/sample.bvh" "$tmp/data/cmu/take_$i.bvh"; done
body() {  # the summary without the run-dependent columns
  python3 -c "
import csv, sys
for r in csv.DictReader(open(sys.argv[1])):
    r.pop('seconds'); r.pop('reused'); print(','.join(r.values()))" "$1/summary.csv"
}
"$bin" batch "$tmp/data/cmu" --out "$tmp/whole" --method grid > /dev/null 2>&1 || fail "unsharded run"

# Slurm: the script as three array tasks.
for id in 1 2 3; do
  SLURM_ARRAY_TASK_ID=$id SLURM_ARRAY_TASK_MIN=1 SLURM_ARRAY_TASK_COUNT=3 SLURM_CPUS_PER_TASK=1 \
    LABANSEG="$bin" LIBRARY="$tmp/data/cmu" OUT="$tmp/slurm" \
    bash "$root/docs/batch/slurm_array.sh" --method grid > "$tmp/slurm$id.log" 2>&1 || fail "slurm task $id: $(tail -2 "$tmp/slurm$id.log")"
done
"$bin" batch --merge "$tmp/slurm" > /dev/null 2>&1 || fail "merge of the Slurm tasks"
if [ "$(body "$tmp/slurm")" = "$(body "$tmp/whole")" ]; then ok; else fail "Slurm tasks: merged summary differs"; fi

# Kubernetes: the Job's command, with completions 3, /data -> scratch.
cmd=$(python3 - "$root/docs/batch/indexed_job.yaml" "$bin" "$tmp/data" <<'PY'
import re, sys, yaml
job = yaml.safe_load(open(sys.argv[1]))
spec = job["spec"]
assert job["kind"] == "Job" and spec["completionMode"] == "Indexed", spec
container = spec["template"]["spec"]["containers"][0]
command = container["command"]
assert command[:2] == ["sh", "-c"], command
script = command[2]
m = re.search(r"--shard-count (\d+)", script)
assert m and int(m.group(1)) == spec["completions"], (script, spec["completions"])
assert container["volumeMounts"][0]["mountPath"] == "/data"
script = script.replace("--shard-count %d" % spec["completions"], "--shard-count 3")
script = script.replace("labanseg batch", sys.argv[2] + " batch --method grid").replace("/data", sys.argv[3])
print(script)
PY
) || fail "reading the Kubernetes Job"
for index in 0 1 2; do
  JOB_COMPLETION_INDEX=$index sh -c "$cmd" > "$tmp/pod$index.log" 2>&1 || fail "pod $index: $(tail -2 "$tmp/pod$index.log")"
done
"$bin" batch --merge "$tmp/data/cmu.segments" > /dev/null 2>&1 || fail "merge of the pods"
if [ "$(body "$tmp/data/cmu.segments")" = "$(body "$tmp/whole")" ]; then ok; else fail "Kubernetes pods: merged summary differs"; fi
finish
