#!/usr/bin/env python3
"""Issue 28's table from `run.sh optimal`'s records: per cell (source, density, n), auto's
first and final actions at 1 s and 10 s (the 1 s figures read from the 10 s run's improvement
trace) against the planner `optimal` (the optimum among candidates where it closed) and the
lower bound. Source: `gen` for `trlb generate` instances, `TRLB` for the shared arrangement
pairs. "auto closed": auto's own statistics say `optimal_among_candidates` (its optimal-search
step proved its plan shortest among candidates).

    python3 docs/experiments/gap.py docs/experiments/results/optimal.jsonl
"""
import collections
import json
import sys


def at(trace, t):
    """Actions of the last improvement at or before t seconds (None before the first)."""
    done = [i["actions"] for i in trace if i["time_s"] <= t]
    return done[-1] if done else None


def main(path):
    runs = collections.defaultdict(dict)
    for line in open(path):
        r = json.loads(line)
        source = "gen" if r["instance"].startswith("gen:") else "TRLB"
        runs[(source, round(r["density"], 2), r["n"], r["instance"])][r["planner"]] = r
    cells = collections.defaultdict(list)
    for (source, d, n, _), by in sorted(runs.items()):
        if "auto" in by and "optimal" in by:
            cells[(source, d, n)].append(by)
    print("| source | D | n | instances | optimal: solved / closed | LB reached by optimum | "
          "auto 1 s: solved, first / final vs optimum | auto 10 s: first / final vs optimum | "
          "auto 10 s = optimum | auto 10 s = LB | auto closed |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for (source, d, n), rows in sorted(cells.items()):
        opt = [r["optimal"] for r in rows]
        solved = [o for o in opt if o["solved"]]
        closed = [o for o in solved if o.get("optimal_among_candidates")]
        lb_hit = sum(1 for o in closed if o["actions"] == o["lower_bound"])

        def excess(seconds, first):
            xs, solved_by = [], 0
            for r in rows:
                a, o = r["auto"], r["optimal"]
                trace = a.get("improvements") or []
                v = (trace[0]["actions"] if trace and trace[0]["time_s"] <= seconds else None) if first else at(trace, seconds)
                if v is None:
                    continue
                solved_by += 1
                if o.get("optimal_among_candidates"):
                    xs.append(v / o["actions"] - 1)
            mean = 100 * sum(xs) / len(xs) if xs else float("nan")
            return solved_by, mean

        s1, f1 = excess(1.0, True)
        _, l1 = excess(1.0, False)
        _, f10 = excess(10.0, True)
        s10, l10 = excess(10.0, False)
        eq = sum(1 for r in rows if r["optimal"].get("optimal_among_candidates") and r["auto"]["solved"]
                 and r["auto"]["actions"] <= r["optimal"]["actions"])
        eq_lb = sum(1 for r in rows if r["auto"]["solved"] and r["auto"]["proven_optimal"])
        auto_closed = sum(1 for r in rows if r["auto"]["solved"] and r["auto"].get("optimal_among_candidates"))
        print(f"| {source} | {d} | {n} | {len(rows)} | {len(solved)} / {len(closed)} | {lb_hit} / {len(closed)} | "
              f"{s1}, +{f1:.1f} % / +{l1:.1f} % | +{f10:.1f} % / +{l10:.1f} % | {eq} / {len(closed)} | {eq_lb} / {s10} | "
              f"{auto_closed} / {s10} |")


if __name__ == "__main__":
    main(sys.argv[1])
