# Shared by the Blender check scripts of this folder: inputs from the shared data that may be
# absent (a user's clone) and the exit status of a run.
import os
import sys


def present(tool, path, fail):
    """True when `path` exists; else prints a visible SKIPPED line (or calls `fail` under
    LABANSEG_REQUIRE_DATA=1, as CI sets it) and returns False."""
    if os.path.exists(path):
        return True
    if os.environ.get("LABANSEG_REQUIRE_DATA") == "1":
        fail(f"missing input {path} (LABANSEG_REQUIRE_DATA=1)")
    print(f"{tool}: SKIPPED (missing): {path}")
    return False


def finish(tool, checked, summary):
    """Prints `summary` after `checked` inputs, or exits 77 (CTest's skip) when there were none."""
    if checked == 0:
        print(f"{tool}: SKIPPED: no input file exists")
        sys.exit(77)
    print(f"{tool}: {summary}")
