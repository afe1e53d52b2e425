#!/usr/bin/env python3
"""Issue 30's "Several arms" table from `trlb bench` records (docs/experiments/run.sh arms):
two arms in the two-sided setting, per cell (overlap o, density, n) over the instance seeds:
instances solved (a plan and its schedule), the mean makespan over the single-arm execution
time of `auto`'s plan for one arm (o = 1 only, the second file), the mean makespan over the
same plan's makespan under the issue's naive baseline (`naive`) and under `naive-parallel`
(over the instances where the baseline schedules the plan; how many in brackets when not
all), mean and largest planning time (`solve`, scheduling included), mean handoffs.

    python3 docs/experiments/arms.py ARMS.jsonl SINGLE.jsonl

The cell of a run is read from its set, a folder .../o=O/d=D/n=N (single-arm runs:
.../single/d=D/n=N), its instance seed from the instance's name (the generator spec's seed=K).
A run whose plan cannot be scheduled (no free handoff pose, recorded as an error) counts as
not solved.
"""
import collections
import json
import re
import sys

CELL = re.compile(r"(?:o=(?P<o>[0-9.]+)|single)/d=(?P<d>[0-9.]+)/n=(?P<n>[0-9]+)/?$")
SEED = re.compile(r"seed=(?P<seed>[0-9]+)")


def runs(path):
    """(o or None, d, n, instance seed) -> the record."""
    out = {}
    for line in open(path):
        r = json.loads(line)
        m, s = CELL.search(r["set"]), SEED.search(r["instance"])
        if not (m and s):
            sys.exit(f"{path}: {r['set']} {r['instance']}: not a set .../o=O/d=D/n=N of a spec with seed=K")
        o = float(m["o"]) if m["o"] is not None else None
        out[(o, float(m["d"]), int(m["n"]), int(s["seed"]))] = r
    return out


def mean(v):
    return sum(v) / len(v) if v else None


def ratio(v, total):
    """The mean of v, with how many it averages when not all `total`."""
    m = mean(v)
    if m is None:
        return "-"
    return f"{m:.3f}" if len(v) == total else f"{m:.3f} ({len(v)})"


def main(arms_path, single_path):
    arms, single = runs(arms_path), runs(single_path)
    cells = collections.defaultdict(list)
    for (o, d, n, seed), r in arms.items():
        cells[(o, d, n)].append((seed, r))
    print("| o | density | n | solved | makespan / single arm | makespan / naive | makespan / naive-parallel "
          "| planning ms (mean, max) | handoffs |")
    print("|---|---|---|---|---|---|---|---|---|")
    for (o, d, n) in sorted(cells, key=lambda c: (-c[0], c[1], c[2])):
        rs = cells[(o, d, n)]
        ok = [(s, r) for s, r in rs if r.get("solved") and r.get("makespan_s") is not None]
        vs_single = []
        if o == 1.0:
            for s, r in ok:
                one = single.get((None, d, n, s))
                if one and one.get("execution_time_s"):
                    vs_single.append(r["makespan_s"] / one["execution_time_s"])
        naive = [r["makespan_s"] / r["naive_makespan_s"] for _, r in ok if r.get("naive_makespan_s")]
        par = [r["makespan_s"] / r["naive_parallel_makespan_s"] for _, r in ok if r.get("naive_parallel_makespan_s")]
        ms = [1000 * r["time_s"] for _, r in ok]
        plan = f"{mean(ms):.0f}, {max(ms):.0f}" if ms else "-"
        handoffs = mean([r.get("handoffs", 0) for _, r in ok])
        print(f"| {o:g} | {d:g} | {n} | {len(ok)}/{len(rs)} | {ratio(vs_single, len(ok)) if o == 1.0 else '-'} "
              f"| {ratio(naive, len(ok))} | {ratio(par, len(ok))} | {plan} "
              f"| {'-' if handoffs is None else f'{handoffs:.1f}'} |")


if __name__ == "__main__":
    main(*sys.argv[1:3])
