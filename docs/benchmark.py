#!/usr/bin/env python3
"""Builds the benchmark suite, tunes every method leave-one-source-out and writes docs/benchmark.md.

Run through docs/make_benchmark.sh (from the repository root, data paths repository-relative).
Every number in the report comes from a `labanseg tune` or `labanseg eval` run of this script;
nothing is typed in by hand.
"""
import argparse
import concurrent.futures
import json
import os
import random
import shutil
import subprocess
import sys
import tempfile
import time

METHODS = ["lma", "lma-paper", "velocity", "kcs", "pca", "grid", "random"]

# Ablation rows: lma from its pinned start with the changes of issue 19 on or off.
# NAME -> (start parameters over the pinned start, extra `tune` arguments, what it is). An option
# a row leaves off is held off (--fixed) so that the tuner cannot switch it on.
# "length_prior_s": "learned" is replaced per fold by the geometric mean length of the tuning
# sources' truth spans (learned_length_s).
CALIBRATED = {"pruned_speed_fraction": 0.3, "min_peak_speed": 0, "min_peak_fraction": 0.3}
LENGTH_PRIOR = {"w_length": 1, "length_prior_s": "learned", "max_length_s": 6}
NO_CALIBRATION = ["pruned_speed_fraction", "min_peak_fraction"]
NO_LENGTH = ["w_length"]
# Behaviour candidates (method_lma.cpp, activity_change.h): off in every other row (their
# parameters are not tuned unless freed). The start: peaks at half the take's largest novelty,
# a behaviour worth one z-score.
BEHAVIOURS = {"behaviour_fraction": 0.5, "behaviour_score": 1.0}
# Whole behaviours (method_lma.cpp, behaviours.h): off in every other row. The start: a behaviour
# in which the decoder chose nothing is one motion; the tuner tries -1 (off) and 1 from there.
WHOLE_BEHAVIOURS = {"behaviour_motions": 0}
# The start: a behaviour half of whose activity lies outside the decoder's motions is one motion.
UNEXPLAINED_BEHAVIOURS = {"behaviour_unexplained": 0.5}
# The same, with the whole behaviour's own activity gate freed: the start is the decoder's gate
# (min_peak_speed 2 body units/s), so the row starts where lma_unexplained_behaviours does.
BEHAVIOUR_GATE = dict(UNEXPLAINED_BEHAVIOURS, behaviour_min_peak_speed=2.0)
# The same, with each whole behaviour less a transition at each end where it meets another
# (behaviour_trim_s); the start is no trim, where lma_unexplained_behaviours starts.
TRIMMED_BEHAVIOURS = dict(UNEXPLAINED_BEHAVIOURS, behaviour_trim_s=0.0)
# The behaviours lma keeps whole at the behaviour grid's choice once PERFORM run chains joined it
# (docs/behaviours.md: activity window 1 s, type scale 1.25, refinement 3 s) instead of its
# choice on the Bandai chains alone (1.5 s, 1, 2 s, pinned in every other row).
REGRIDDED_BEHAVIOURS = {"behaviour_window_s": 1.0, "behaviour_type_scale": 1.25, "behaviour_refine_s": 3.0}
# ... and at its choice once Bandai style-run chains joined too (docs/behaviours.md: kernel 1.5 s,
# window 2 s, type scale 1, each pair's cut floored at its stretches' own scale, refinement 3 s).
STYLED_BEHAVIOURS = {"behaviour_kernel_s": 1.5, "behaviour_window_s": 2.0, "behaviour_type_scale": 1.0,
                     "behaviour_pair_floor": 1.0, "behaviour_refine_s": 3.0}

# Offline deciding as locally as the stream (issue 20; method_lma.cpp): the decoder commits the
# motions ending 4 frames behind the latest end it has seen, never revised (the stream's
# commit_delay_frames), and a candidate's Effort terms see no frame after its end (the stream's
# effort_after_frames 0).
LOCAL_DECISIONS = {"decoder_commit_frames": 4, "effort_after_end": 0}
# Rows whose Effort model is not the benchmark's: row -> the model file in the work folder.
# benchmark_training_stats.lsm standardises the nets' inputs with its training set's statistics
# (`labanseg train --no-standardize`) instead of each take's, as the stream can.
TRAINING_STATS_MODEL = "benchmark_training_stats.lsm"
ROW_MODELS = {"lma_training_stats": TRAINING_STATS_MODEL, "lma_local_training_stats": TRAINING_STATS_MODEL}


def freed_row(name, start, description, pinned=None):
    """A row with learned pair weights whose `start` options (off in every other row) the tuner
    may move; `pinned` options are set and held; calibration and the length prior held off."""
    return (name, dict(start, **(pinned or {})), ["--learn-pair-weights", "--fixed", ",".join(NO_CALIBRATION + NO_LENGTH),
                                                  "--free", ",".join(start)], description)


VARIANTS = [
    ("lma_before", {}, ["--fixed", ",".join(NO_CALIBRATION + NO_LENGTH)],
     "`lma` as it was before this benchmark (hand-chosen pair weights, absolute thresholds, 3.33 s cap)"),
    ("lma_calibrated", CALIBRATED, ["--fixed", ",".join(NO_LENGTH)],
     "thresholds calibrated on the take (fractions of its 95th-percentile speeds)"),
    ("lma_length_prior", LENGTH_PRIOR, ["--fixed", ",".join(NO_CALIBRATION)],
     "length prior learned from truth, candidates up to 6 s"),
    ("lma_learned_weights", {}, ["--learn-pair-weights", "--fixed", ",".join(NO_CALIBRATION + NO_LENGTH)],
     "pair-score weights learned from the tuning sources' truth (logistic regression)"),
    ("lma_all", dict(CALIBRATED, **LENGTH_PRIOR), ["--learn-pair-weights"], "all three changes"),
    freed_row("lma_behaviours", BEHAVIOURS,
              "learned weights and behaviour candidates: the stretches between the take's activity changes "
              "(whole-body novelty peaks), one motion whatever their length"),
    freed_row("lma_whole_behaviours", WHOLE_BEHAVIOURS,
              "learned weights, and each behaviour of the take (`labanseg behaviours`) in which the decoder chose "
              "at most `behaviour_motions` motions is one motion instead of them"),
    freed_row("lma_unexplained_behaviours", UNEXPLAINED_BEHAVIOURS,
              "learned weights, and each behaviour of the take whose active frames the decoder's motions leave "
              "unexplained for at least the share `behaviour_unexplained` is one motion instead of them"),
    freed_row("lma_behaviour_gate", BEHAVIOUR_GATE,
              "as `lma_unexplained_behaviours`, and a whole behaviour's fastest limb must reach its own speed "
              "`behaviour_min_peak_speed` instead of the decoder's gate for short motions (slow styles' bows "
              "and waves)"),
    freed_row("lma_trimmed_behaviours", TRIMMED_BEHAVIOURS,
              "as `lma_unexplained_behaviours`, and a behaviour kept whole is one motion less `behaviour_trim_s` "
              "at each end where it meets another behaviour (the transition between two activities belongs to "
              "neither)"),
    freed_row("lma_regridded_behaviours", TRIMMED_BEHAVIOURS,
              "as `lma_trimmed_behaviours`, with the behaviours it keeps whole found at the behaviour grid's "
              "choice once PERFORM run chains joined it (activity window 1 s, type scale 1.25, refinement 3 s; "
              "docs/behaviours.md) instead of its choice on the Bandai chains alone (1.5 s, 1, 2 s)",
              pinned=REGRIDDED_BEHAVIOURS),
    freed_row("lma_styled_behaviours", TRIMMED_BEHAVIOURS,
              "as `lma_trimmed_behaviours`, with the behaviours it keeps whole found at the behaviour grid's "
              "choice once Bandai style-run chains joined it too (kernel 1.5 s, activity window 2 s, type scale 1, "
              "each pair's cut floored at its stretches' own repetition scale, refinement 3 s; docs/behaviours.md) "
              "instead of its choice on the Bandai chains alone (2.5 s, 1.5 s, 1, one cut, 2 s)",
              pinned=STYLED_BEHAVIOURS),
    freed_row("lma_local_decisions", TRIMMED_BEHAVIOURS,
              "as `lma_trimmed_behaviours`, deciding as locally as the stream: the decoder commits the motions "
              "ending 4 frames behind the latest end it has seen and never revises them, and a candidate's Effort "
              "terms see no frame after its end",
              pinned=LOCAL_DECISIONS),
    freed_row("lma_local_commit", TRIMMED_BEHAVIOURS,
              "`lma_local_decisions`' commitment alone: the decoder commits 4 frames behind the latest end, the "
              "Effort terms still see the window after a candidate's end",
              pinned={"decoder_commit_frames": LOCAL_DECISIONS["decoder_commit_frames"]}),
    freed_row("lma_no_after_window", TRIMMED_BEHAVIOURS,
              "`lma_local_decisions`' Effort terms alone: no window after a candidate's end, the whole take's "
              "optimum decided",
              pinned={"effort_after_end": LOCAL_DECISIONS["effort_after_end"]}),
    freed_row("lma_training_stats", TRIMMED_BEHAVIOURS,
              "as `lma_trimmed_behaviours`, with an Effort model that standardises the nets' inputs with its "
              "training set's statistics (`labanseg train --no-standardize`) instead of each take's"),
    freed_row("lma_local_training_stats", TRIMMED_BEHAVIOURS,
              "both: `lma_local_decisions` with `lma_training_stats`'s model (what the stream can decide "
              "causally, but for its running pair-term standardisation)",
              pinned=LOCAL_DECISIONS),
]
# The `lma` row of the method tables: the variant the held-out means favour (chosen before the
# final run from the ablation, and named in the report).
LMA_ROW = os.environ.get("LMA_ROW", "lma_trimmed_behaviours")

TOLERANCE_S = 0.5
START = time.time()


def log(message):
    print("[%4d s] %s" % (time.time() - START, message), file=sys.stderr, flush=True)


def run(args, stdout=None):
    """Runs a command; on failure prints its stderr and stops the benchmark."""
    p = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        sys.stderr.write("command failed (%d): %s\n%s" % (p.returncode, " ".join(args), p.stderr))
        raise SystemExit(1)
    if stdout:
        with open(stdout, "w") as f:
            f.write(p.stdout)
    return p.stdout


def rel(path):
    return os.path.relpath(path)


# ---------------------------------------------------------------------------------------------
# 1. The suite: sources of takes with truth.

def perform_clips(data):
    """perform-effort clips by action, sorted by name."""
    folder = os.path.join(data, "perform-effort")
    by_action = {}
    for name in sorted(os.listdir(folder)):
        if name.endswith(".bvh"):
            by_action.setdefault(name.split("_")[0], []).append(os.path.join(folder, name))
    return by_action


def bandai_chains_clips(data):
    """One chain per style: its bow, bye, byebye, guide and first walk in a seeded order, plus one
    chain of respond and the two calls (normal style only): 16 chains, every clip a motion."""
    folder = os.path.join(data, "bandai1")
    styles = sorted({n.split("_")[2] for n in os.listdir(folder) if n.startswith("dataset-1_bow_")})
    rng = random.Random(19)
    chains = []
    for style in styles:
        clips = [os.path.join(folder, "dataset-1_%s_%s_001.bvh" % (c, style))
                 for c in ("bow", "bye", "byebye", "guide", "walk")]
        rng.shuffle(clips)
        chains.append((style, clips))
    chains.append(("respond_call", [os.path.join(folder, n) for n in (
        "dataset-1_call_normal_001.bvh", "dataset-1_respond_normal_001.bvh", "dataset-1_call_normal_002.bvh")]))
    return chains


def build_suite(bin_path, data, work):
    """Trains the benchmark's Effort model and writes the chains and work/suite.json."""
    by_action = perform_clips(data)
    # The Effort model never sees a chained clip: it is trained on the odd-numbered clips of every
    # action, and the PERFORM chains are made of the even-numbered ones.
    corpus = os.path.join(work, "corpus")
    os.makedirs(corpus, exist_ok=True)
    for clips in by_action.values():
        for c in clips[1::2]:
            link = os.path.join(corpus, os.path.basename(c))
            if not os.path.lexists(link):  # a work folder kept from an earlier run holds it already
                os.symlink(os.path.abspath(c), link)
    log("training the benchmark's Effort model on %d clips" % len(os.listdir(corpus)))
    t0 = time.time()
    model = os.path.join(work, "benchmark.lsm")
    run([bin_path, "train", "--corpus", corpus, "--out", model, "--restarts", "2", "--threads", "2", "--quiet"])
    train_s = time.time() - t0
    run([bin_path, "train", "--corpus", corpus, "--out", os.path.join(work, TRAINING_STATS_MODEL), "--restarts", "2",
         "--threads", "2", "--quiet", "--no-standardize"])

    chains = os.path.join(work, "chains")
    os.makedirs(chains, exist_ok=True)

    def chain(name, clips, seed, flow):
        out = os.path.join(chains, name + ".bvh")
        truth = os.path.join(chains, name + ".csv")
        # Flowing: no holds, the chain's default 0.5 s eased transition (0.2 s joined unrelated
        # poses, the end of a bow and the start of a walk, faster than any captured motion).
        extra = ["--min-hold", "0", "--max-hold", "0"] if flow else []
        run([bin_path, "chain"] + clips + ["--out", out, "--truth", truth, "--seed", str(seed), "--quiet"] + extra)
        return {"take": os.path.relpath(out, work), "truth": os.path.relpath(truth, work)}

    log("chains")
    perform = []
    for i, (action, clips) in enumerate(sorted(by_action.items())):
        chained = clips[0::2][:10]
        perform.append(chain("perform_%s_holds" % action, chained, i + 1, False))
        perform.append(chain("perform_%s_flow" % action, chained, i + 1, True))
    bandai = [chain("bandai_%s" % name, clips, i + 1, True) for i, (name, clips) in enumerate(bandai_chains_clips(data))]

    def data_path(*parts):
        return os.path.relpath(os.path.join(data, *parts), work)

    suite = {"version": 1, "sources": [
        {"name": "perform", "description": "PERFORM chains: 10 clips of one action each, 5 actions, with idle holds "
         "(0.3-1.5 s, 0.5 s transitions) and flowing (0.5 s transitions, no holds)", "takes": perform},
        {"name": "bandai", "description": "Bandai-Namco chains: one per style (bow, bye, byebye, guide, walk in a "
         "seeded order) and respond+call, flowing (0.5 s transitions, no holds)", "takes": bandai},
        {"name": "cmu86", "description": "CMU 86_01 against the hand-made motion spans 86_01.motions.csv",
         "takes": [{"take": data_path("cmu86", "86_01.amc"), "truth": data_path("cmu86", "86_01.motions.csv")}]},
        {"name": "synthetic", "description": "the embedded synthetic sample (procedural character, exact spans)",
         "takes": [{"take": os.path.relpath("assets/takes/sample.bvh", work),
                    "truth": os.path.relpath("assets/takes/sample.truth.csv", work)}]},
        {"name": "behaviours", "tuned": False, "description": "CMU 86_01 and 13_29 behaviour truth (boundary "
         "recall and precision only; never tuned on)",
         "takes": [{"take": data_path("cmu86", "86_01.amc"), "behaviours": data_path("cmu86", "86_01.behaviours.csv")},
                   {"take": data_path("cmu13", "13_29.amc"), "behaviours": data_path("cmu13", "13_29.behaviours.csv")}]},
    ]}
    path = os.path.join(work, "suite.json")
    with open(path, "w") as f:
        json.dump(suite, f, indent=1)
    return path, model, train_s, suite


def learned_length_s(bin_path, work, suite, sources):
    """The geometric mean length (s) of the truth spans of `sources`: the length prior's typical
    length, learned from the tuning sources only."""
    import math
    logs = []
    for s in suite["sources"]:
        if s["name"] not in sources:
            continue
        for t in s["takes"]:
            take = os.path.join(work, t["take"])
            fps = json.loads(run([bin_path, "info", take, "--json"]))["fps"]
            with open(os.path.join(work, t["truth"])) as f:
                header = f.readline().strip().split(",")
                for line in f:
                    row = dict(zip(header, line.strip().split(",")))
                    length = (int(row["end_frame"]) - int(row["start_frame"]) + 1) / fps
                    logs.append(math.log(length))
    return round(math.exp(sum(logs) / len(logs)), 3)


# ---------------------------------------------------------------------------------------------
# 2. Tuning and evaluation jobs.

def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--data", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    jobs = int(os.environ.get("JOBS", "2"))
    evals = os.environ.get("MAX_EVALUATIONS", "30")
    work = os.environ.get("WORK") or tempfile.mkdtemp(prefix="labanseg-benchmark-")
    os.makedirs(work, exist_ok=True)
    try:
        report(a, jobs, evals, work)
    finally:
        if os.environ.get("KEEP_WORK", "0") != "1" and not os.environ.get("WORK"):
            shutil.rmtree(work, ignore_errors=True)


def report(a, jobs, evals, work):
    suite_path, model, train_s, suite = build_suite(a.bin, a.data, work)

    def model_for(row):
        """The Effort model file a row runs with (ROW_MODELS, else the benchmark's)."""
        return os.path.join(work, ROW_MODELS[row]) if row in ROW_MODELS else model

    tuned_sources = [s["name"] for s in suite["sources"] if s.get("tuned", True)]
    all_sources = [s["name"] for s in suite["sources"]]
    params_dir = os.path.join(work, "params")
    evals_dir = os.path.join(work, "evals")
    os.makedirs(params_dir, exist_ok=True)
    os.makedirs(evals_dir, exist_ok=True)
    def base_for(row):
        return ["--suite", suite_path, "--model", model_for(row), "--threads", "1", "--tolerance", str(TOLERANCE_S)]

    rows = [(m, m, {}, [], "") for m in METHODS if m != "lma"] + [(n, "lma", p, x, d) for n, p, x, d in VARIANTS]
    with open("docs/benchmark_start.json") as f:
        pinned = json.load(f)["start"]
    learned = {fold: learned_length_s(a.bin, work, suite, [s for s in tuned_sources if s != fold])
               for fold in tuned_sources}
    learned["all"] = learned_length_s(a.bin, work, suite, tuned_sources)
    log("length prior learned per fold: " + ", ".join("%s %.2f s" % kv for kv in sorted(learned.items())))
    start_files = {}
    for name, method, params, _, _ in rows:
        for fold in tuned_sources + ["all"]:
            start_files[(name, fold)] = os.path.join(params_dir, "%s.%s.start.json" % (name, fold))
            start = dict(pinned[method])
            start.update({k: (learned[fold] if v == "learned" else v) for k, v in params.items()})
            with open(start_files[(name, fold)], "w") as f:
                json.dump({"method": method, "params": start}, f, sort_keys=True)

    # Tunes: every row on every fold (all tuned sources but one) and on all of them (the shipped
    # defaults); velocity also on each source alone (the oracle the issue compares against).
    tunes = []
    for name, method, _, extra, _ in rows:
        for fold in tuned_sources + ["all"]:
            tunes.append((name, method, fold, (["--hold-out", fold] if fold != "all" else []) + extra))
    for fold in tuned_sources:
        tunes.append(("velocity", "velocity", "oracle_" + fold, ["--source", fold]))
    tune_time = {}
    reused = set()  # tunings kept from an earlier run (REUSE_TUNES=1)
    start_files_folds = set(tuned_sources + ["all"])

    def tune(job):
        name, method, fold, select = job
        out = os.path.join(params_dir, "%s.%s.json" % (name, fold))
        t0 = time.time()
        start = start_files[(name, fold if fold in start_files_folds else "all")]
        command = [a.bin, "tune", "--method", method, "--params", start, "--out", out,
                   "--max-evaluations", evals] + base_for(name) + select
        # REUSE_TUNES=1: a tuning whose command, start and output are kept from an earlier run of
        # this work folder is not run again (a rerun after the defaults changed re-evaluates only).
        with open(start) as f:
            key = json.dumps([command, f.read()])
        stamp = out + ".command"
        if os.environ.get("REUSE_TUNES") == "1" and os.path.exists(out) and os.path.exists(stamp):
            with open(stamp) as f:
                kept = json.load(f)
            if kept["key"] == key:
                tune_time[(name, fold)] = kept["seconds"]
                reused.add((name, fold))
                return job
        run(command, stdout=out + ".log")
        tune_time[(name, fold)] = time.time() - t0
        with open(stamp, "w") as f:
            json.dump({"key": key, "seconds": tune_time[(name, fold)]}, f)
        return job

    log("%d tunes, %d at a time, budget %s evaluations each" % (len(tunes), jobs, evals))
    with concurrent.futures.ThreadPoolExecutor(jobs) as pool:
        for k, job in enumerate(pool.map(tune, tunes)):
            log("tuned %d/%d: %s on %s (%.0f s)" % (k + 1, len(tunes), job[0], job[2], tune_time[(job[0], job[2])]))

    # Evaluations: each row's fold parameters on the source held out of that fold; the shipped
    # defaults (no parameters) and the all-sources tuning on every source; the velocity oracle.
    evaluations = []
    for name, method, _, _, _ in rows:
        for src in tuned_sources:
            evaluations.append((name, method, "heldout", src, os.path.join(params_dir, "%s.%s.json" % (name, src))))
        for src in all_sources:
            evaluations.append((name, method, "all", src, os.path.join(params_dir, "%s.all.json" % name)))
    for method in METHODS:  # the code's defaults, once per method
        for src in all_sources:
            evaluations.append((method, method, "defaults", src, None))
    for src in tuned_sources:
        evaluations.append(("velocity", "velocity", "oracle", src, os.path.join(params_dir, "velocity.oracle_%s.json" % src)))

    def evaluate(job):
        name, method, kind, src, params = job
        out = os.path.join(evals_dir, "%s.%s.%s.json" % (name, kind, src))
        run([a.bin, "eval", "--source", src, "--method", method, "--json"] + base_for(name) +
            (["--params", params] if params else []), stdout=out)
        return job

    log("%d evaluations" % len(evaluations))
    with concurrent.futures.ThreadPoolExecutor(jobs) as pool:
        list(pool.map(evaluate, evaluations))

    # Pictures: held-out similarity per method on each source (score_chart), heatmaps of lma.
    log("pictures")
    for src in tuned_sources:
        files = [os.path.join(params_dir, "%s.%s.json" % (LMA_ROW if m == "lma" else m, src)) for m in METHODS]
        run([a.bin, "eval", "--source", src, "--chart", "docs/benchmark_%s.png" % src] + base_for(LMA_ROW) + ["--params"] + files)
    # The picture titles name the take as given: the chain by its name inside the work folder,
    # 86_01 repository-relative.
    bandai = next(s for s in suite["sources"] if s["name"] == "bandai")["takes"][0]
    for tag, take, truth, cwd in (
            ("cmu86", os.path.join(a.data, "cmu86", "86_01.amc"), os.path.join(a.data, "cmu86", "86_01.motions.csv"), "."),
            ("bandai", bandai["take"], bandai["truth"], work)):
        p = subprocess.run([os.path.abspath(a.bin), "segment", take, "--method", "lma", "--model", os.path.abspath(model_for(LMA_ROW)), "--truth", truth,
                            "--params", os.path.abspath(os.path.join(params_dir, "%s.all.json" % LMA_ROW)),
                            "--heatmap", os.path.abspath("docs/benchmark_heatmap_%s.png" % tag), "--out", os.devnull],
                           cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if p.returncode != 0:
            sys.stderr.write(p.stderr)
            raise SystemExit(1)

    import benchmark_format
    text = benchmark_format.format_report(
        suite=suite, rows=rows, methods=METHODS, lma_row=LMA_ROW, tuned_sources=tuned_sources, evals_dir=evals_dir,
        params_dir=params_dir, tune_time=tune_time, reused=len(reused), train_s=train_s, budget=evals, jobs=jobs,
        total_s=time.time() - START, tolerance=TOLERANCE_S)
    with open(a.out, "w") as f:
        f.write(text)
    log("wrote %s" % a.out)


if __name__ == "__main__":
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    main()
