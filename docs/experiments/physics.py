"""The MuJoCo measurement of docs/RESULTS.md (issue 29): TRLB disc cells D = 0.3, 0.5 and
n = 20, 40 of the published files (pairs (0,1), (2,3), (4,5) of each cell), planned by auto
(seed 0, 2 s), executed by trlb.mujoco on a 0.6 m table (gripper 0.5 m/s, 0.5 s per pick and
per place). Prints one line per cell: the share executing cleanly, the worst final error,
the largest displacement, contacts, and the MuJoCo wall time per action.

    MUJOCO_GL=egl python docs/experiments/physics.py [BENCHMARKS_DIR]
"""

import sys
import time
from pathlib import Path

import trlb
import trlb.mujoco

root = Path(sys.argv[1] if len(sys.argv) > 1 else "../shared/benchmarks") / "trlb" / "disks"
print("| cell | clean | worst final error | worst displacement | contacts | wall s / action |")
print("|---|---|---|---|---|---|")
for density in ["0.3", "0.5"]:
    for n in [20, 40]:
        clean, err, deg, disp, contacts, wall, actions = 0, 0.0, 0.0, 0.0, 0, 0.0, 0
        pairs = [(0, 1), (2, 3), (4, 5)]
        for a, b in pairs:
            cell = root / f"D={density}" / f"n={n}"
            inst = trlb.Instance.from_file(cell / f"{a}_{n}_{density}.json", cell / f"{b}_{n}_{density}.json")
            inst = inst.with_robot({"pick_time": 0.5, "place_time": 0.5})
            result = trlb.solve(inst, seed=0, time_limit=2.0)
            started = time.perf_counter()
            r = trlb.mujoco.execute(inst, result, table_m=0.6, speed_m_s=0.5)
            wall += time.perf_counter() - started
            actions += len(r["actions"])
            clean += r["ok"]
            err, deg = max(err, r["max_error_m"]), max(deg, r["max_error_deg"])
            disp, contacts = max(disp, r["max_displacement_m"]), contacts + r["contacts"]
            for f in r["failures"]:
                print(f"  D={density} n={n} ({a},{b}): {f}", file=sys.stderr)
        print(
            f"| D={density} n={n} | {clean}/{len(pairs)} | {err * 1000:.2f} mm, {deg:.2f} deg | "
            f"{disp * 1000:.2f} mm | {contacts} | {wall / actions:.2f} |",
            flush=True,
        )
