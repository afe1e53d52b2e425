#!/usr/bin/env python3
"""Issue 27's first-plan table from `trlb bench --first-plan` records: per cell (class,
density, n) and planner, the distribution of the time to the first plan over instances and
planner seeds (median, p90, max), the runs solved within 1 s and the first plans' actions per
object. A run without a plan counts as its time limit (so it lands at the top of the
distribution); `auto`'s time is that of the first entry of its improvement trace (its lower
bound comes after), a TRLB planner's includes the lower bound computed before it plans.
Last, per cell: `auto`'s worst ratio, over its runs (instances and seeds), to the fastest of
the other planners of the file run alone on that instance with seed 0.

    python3 docs/experiments/first.py docs/experiments/results/dense-first.jsonl
"""
import collections
import json
import math
import sys


def first_time(r):
    """Seconds to the first plan, or the limit when the run found none."""
    trace = r.get("improvements") or []
    if r.get("actions") is None:
        return r["time_limit_s"]
    return trace[0]["time_s"] if trace else r["time_s"]


def quantile(values, q):
    """The smallest value with at least a share q of the values at or below it."""
    v = sorted(values)
    return v[max(0, math.ceil(q * len(v)) - 1)]


def ms(x):
    return f"{1000 * x:.1f}"


def main(path):
    runs = collections.defaultdict(list)
    for line in open(path):
        r = json.loads(line)
        if not r.get("first_plan"):
            sys.exit(f"{path}: a run without --first-plan ({r['instance']}): not a first-plan sweep")
        cell = (r["class"], round(r["density"], 2), r["n"])
        runs[(cell, r["planner"])].append(r)
    print("| cell | planner | runs | median ms | p90 ms | max ms | solved within 1 s | actions / n |"
          " auto / fastest member (seed 0), worst |")
    print("|---|---|---|---|---|---|---|---|---|")
    for (cell, planner), rs in sorted(runs.items(), key=lambda kv: (kv[0][0], kv[0][1] != "auto", kv[0][1])):
        times = [first_time(r) for r in rs]
        within = sum(1 for r, t in zip(rs, times) if r.get("actions") is not None and t <= 1.0)
        per = [r["actions"] / r["n"] for r in rs if r.get("actions") is not None]
        ratio = ""
        if planner == "auto":
            worst = None
            for r in rs:
                alone = [first_time(o) for (c, p), os in runs.items() if c == cell and p != "auto"
                         for o in os if o["instance_hash"] == r["instance_hash"] and o["seed"] == 0]
                if alone:
                    q = first_time(r) / min(alone)
                    worst = q if worst is None else max(worst, q)
            ratio = "" if worst is None else f"{worst:.1f}x"
        mean = f"{sum(per) / len(per):.3f}" if per else ""
        name = f"{cell[0]} D={cell[1]} n={cell[2]}"
        print(f"| {name} | {planner} | {len(rs)} | {ms(quantile(times, 0.5))} | {ms(quantile(times, 0.9))} |"
              f" {ms(max(times))} | {within}/{len(rs)} | {mean} | {ratio} |")


if __name__ == "__main__":
    main(sys.argv[1])
