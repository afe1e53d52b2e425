"""Plans executed in MuJoCo (trlb.mujoco): the demo plan and one corpus instance of each shape
kind, planned by auto, execute cleanly on a 0.6 m table; a plan edited to put an object onto
another is caught. Skips (with the reason) when MuJoCo is not installed, unless
TRLB_REQUIRE_MUJOCO=1 (set by .ci/run, which installs the `mujoco` extra)."""

import json
import os
import subprocess
import sys

import pytest

import trlb
from conftest import CORPUS, ROOT, trlb_pair

#: The issue's table: instances scaled so that the longer side is 0.6 m.
TABLE_M = 0.6
#: The gripper's speed on that table and the robot's pick and place times (short, so that the
#: suite stays fast; the checks do not depend on them).
ROBOT = {"pick_time": 0.5, "place_time": 0.5}
SPEED_M_S = 0.5


@pytest.fixture(scope="module")
def mj():
    if os.environ.get("TRLB_REQUIRE_MUJOCO") == "1":
        import mujoco  # noqa: F401 (must be there)
    mj = pytest.importorskip(
        "mujoco",
        reason="MuJoCo is not installed (pip install './crates/trlb-py[mujoco]'); TRLB_REQUIRE_MUJOCO=1 makes this a failure",
    )
    import trlb.mujoco

    return mj


def instances():
    disks = trlb_pair("0.3", 10)
    return {
        "demo": trlb.Instance.from_file(ROOT / "examples" / "demo.json"),
        "discs": trlb.Instance.from_file(*disks),
        "rectangles": trlb.Instance.from_file(*trlb_pair("0.3", 10, kind="cuboids")),
        "ellipses": trlb.Instance.from_file(CORPUS / "instances" / "ellipses-0.4-n12.json"),
        "polygons": trlb.Instance.from_file(CORPUS / "instances" / "polygons-0.4-n12.json"),
    }


@pytest.mark.parametrize("name", ["demo", "discs", "rectangles", "ellipses", "polygons"])
def test_plans_of_every_shape_kind_execute_cleanly(mj, name):
    inst = instances()[name].with_robot(ROBOT)
    if name == "polygons":
        assert any(s["kind"] == "polygon" for s in inst.shapes)
    result = trlb.solve(inst, seed=0, time_limit=5.0)
    report = trlb.mujoco.execute(inst, result, table_m=TABLE_M, speed_m_s=SPEED_M_S)
    print(name, trlb.mujoco.format_report(report).splitlines()[-2])
    assert report["ok"], "\n".join(report["failures"])
    assert len(report["actions"]) == len(result.actions)
    assert report["max_error_m"] <= 0.002 and report["max_error_deg"] <= 1.0
    assert report["max_displacement_m"] <= 0.001 and report["contacts"] == 0


def test_a_plan_placing_an_object_onto_another_is_caught(mj):
    inst = instances()["demo"].with_robot(ROBOT)
    result = trlb.solve(inst, seed=0, time_limit=5.0)
    # The first action's object goes to a pose over another object's start (bypassing the
    # planner and the validator: the simulation must see it), then on to its goal.
    first = result.actions[0]
    start = inst.start
    victim = next(k for k, i in enumerate(inst.ids) if i != first[0] and k not in [inst.ids.index(a[0]) for a in result.actions[:1]])
    bad = [(first[0], start[victim][0] + 1.0, start[victim][1], first[3])] + [tuple(a[:4]) for a in result.actions]
    with pytest.raises(trlb.InvalidPlanError):
        trlb.check(inst, bad)
    report = trlb.mujoco.execute(inst, bad, table_m=TABLE_M, speed_m_s=SPEED_M_S, check=False)
    assert not report["ok"]
    a = report["actions"][0]
    assert a["contacts"] or a["displacement_m"] > 0.001, a


def test_the_scene_loads_without_warnings_and_frames_are_written(mj, tmp_path):
    inst = instances()["polygons"]
    model = mj.MjModel.from_xml_string(trlb.mjcf(inst, TABLE_M / max(inst.workspace)))
    data = mj.MjData(model)
    for _ in range(50):
        mj.mj_step(model, data)
    assert [w.number for w in data.warning] == [0] * len(data.warning)
    # A concave polygon is one body of several convex geoms.
    concave = [i for i, s in zip(inst.ids, inst.shapes) if s["kind"] == "polygon"]
    counts = {i: sum(1 for g in range(model.ngeom) if model.geom_bodyid[g] == model.body(f"object_{i}").id) for i in concave}
    assert max(counts.values()) >= 2, counts
    small = trlb.generate("discs:n=3:density=0.2:seed=1").with_robot(ROBOT)
    report = trlb.mujoco.execute(small, trlb.solve(small), tmp_path, table_m=TABLE_M, speed_m_s=SPEED_M_S, fps=4)
    assert report["ok"] and report["frames"]
    assert (tmp_path / "run.gif").stat().st_size > 0


def test_the_command_prints_the_report_and_exits_1_on_a_failed_check(mj, tmp_path, cli):
    demo = ROOT / "examples" / "demo.json"
    plan = tmp_path / "plan.json"
    subprocess.run([cli, "solve", str(demo), "-o", str(plan), "--pick-time", "0.5", "--place-time", "0.5"], check=True, capture_output=True)
    run = lambda *extra: subprocess.run(
        [sys.executable, "-m", "trlb.mujoco", str(demo), str(plan), "--table-m", "0.6", "--speed-m-s", "0.5", *extra],
        capture_output=True, text=True,
    )
    ok = run()
    assert ok.returncode == 0, ok.stdout + ok.stderr
    assert ok.stdout.strip().endswith("ok: every check passed")
    strict = run("--position-tol-m", "1e-9")
    assert strict.returncode == 1 and "FAILED: " in strict.stdout, strict.stdout
    bad = run("--table-m", "-1")
    assert bad.returncode == 2 and "table_m" in bad.stderr
