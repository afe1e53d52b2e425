#!/usr/bin/env python3
"""Anytime curves and the improvement table from `trlb bench` records (issue 27 item 2).

    python3 docs/experiments/anytime.py RECORDS.jsonl [RECORDS.jsonl ...] [--planner auto]

Each file is one run of a binary (e.g. the old and the new one side by side); per file and
cell (class, density, n), over the runs of the planner:

- the table: runs solved, mean and max actions per object at 1 s and at the end of the run
  (the 1 s figure read from the run's improvement trace), mean gap to the lower bound at the
  end, mean improvements after the first plan, and which steps made them;
- the anytime curve: the mean gap to the lower bound (actions / bound - 1) of the plan held
  at each of the times, over the runs that hold one by then (with their count when some do
  not yet).
"""
import collections
import json
import sys

TIMES = [0.01, 0.03, 0.1, 0.3, 1.0, 2.0, 5.0, 10.0]


def at(trace, t):
    """Actions of the last improvement at or before t seconds (None before the first)."""
    done = [i["actions"] for i in trace if i["time_s"] <= t]
    return done[-1] if done else None


def step_name(by):
    """The step of an improvement without its member: "window repair (TBM-...)" -> "window repair"."""
    return by.split(" (")[0]


def cells_of(path, planner):
    cells = collections.defaultdict(list)
    for line in open(path):
        r = json.loads(line)
        if r["planner"] != planner:
            continue
        cells[(r["class"], round(r["density"], 2), r["n"])].append(r)
    return cells


def main(args):
    planner = "auto"
    if "--planner" in args:
        k = args.index("--planner")
        planner = args[k + 1]
        del args[k : k + 2]
    if not args:
        sys.exit(__doc__)
    print("| records | cell | runs | solved | 1 s: mean / max actions per object | end: mean / max actions "
          "per object | end: mean gap | improvements (mean) | by step |")
    print("|---|---|---|---|---|---|---|---|---|")
    curves = []
    for path in args:
        for (cls, d, n), runs in sorted(cells_of(path, planner).items()):
            solved = [r for r in runs if r["solved"]]
            one = [at(r.get("improvements") or [], 1.0) for r in runs]
            one = [a / n for a in one if a is not None]
            end = [r["actions"] / n for r in solved]
            gaps = [r["actions"] / r["lower_bound"] - 1 for r in solved if r["lower_bound"]]
            steps = collections.Counter()
            imps = 0
            for r in solved:
                trace = r.get("improvements") or []
                imps += max(len(trace) - 1, 0)
                steps.update(step_name(i["by"]) for i in trace[1:])

            def mean(xs):
                return sum(xs) / len(xs) if xs else float("nan")

            by = ", ".join(f"{s} {c}" for s, c in steps.most_common())
            print(f"| {path.rsplit('/', 1)[-1]} | {cls} D={d} n={n} | {len(runs)} | {len(solved)} | "
                  f"{mean(one):.3f} / {max(one, default=float('nan')):.3f} | {mean(end):.3f} / "
                  f"{max(end, default=float('nan')):.3f} | {100 * mean(gaps):.1f} % | "
                  f"{imps / max(len(solved), 1):.1f} | {by} |")
            row = []
            for t in TIMES:
                g = []
                for r in solved:
                    a = at(r.get("improvements") or [], t)
                    if a is not None and r["lower_bound"]:
                        g.append(a / r["lower_bound"] - 1)
                cell = f"{100 * mean(g):.1f} %" if g else "-"
                if g and len(g) < len(runs):
                    cell += f" ({len(g)})"
                row.append(cell)
            curves.append((path.rsplit("/", 1)[-1], f"{cls} D={d} n={n}", row))
    print()
    print("Mean gap to the lower bound of the plan held at each time (runs holding one, when not all):")
    print()
    print("| records | cell | " + " | ".join(f"{t:g} s" for t in TIMES) + " |")
    print("|---|---|" + "---|" * len(TIMES))
    for path, cell, row in curves:
        print(f"| {path} | {cell} | " + " | ".join(row) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
