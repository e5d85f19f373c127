#!/usr/bin/env python3
"""One markdown table row from the total line of `labanseg stream-eval` (on stdin), for
docs/stream_tradeoff.sh and docs/stream_causality.sh:

    ... | tail -1 | python3 docs/stream_eval_row.py [--similarity] LEADING_CELL...

The row is the leading cells, then offline segments, ended (ratio), matched share and latency
median / p95; with --similarity also the similarity against truth, offline / stream ("no truth"
when the take had none)."""
import re
import sys

TOTAL = re.compile(r"offline (\d+), ended (\d+) \(([\d.]+)x\), matched ([\d.]+) %.*"
                   r"latency median ([\d.]+) s p95 ([\d.]+) s")
SIMILARITY = re.compile(r"similarity offline (-?[\d.]+) stream (-?[\d.]+)")


def main():
    args = sys.argv[1:]
    similarity = args[:1] == ["--similarity"]
    leading = args[1:] if similarity else args
    line = sys.stdin.read()
    m = TOTAL.search(line)
    if not m:
        sys.exit("stream_eval_row.py: no stream-eval total line in: %r" % line)
    cells = leading + [m.group(1), "%s (%sx)" % (m.group(2), m.group(3)), "%s %%" % m.group(4),
                       "%s / %s s" % (m.group(5), m.group(6))]
    if similarity:
        s = SIMILARITY.search(line)
        cells.append("%s / %s" % (s.group(1), s.group(2)) if s else "no truth")
    print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
