"""The trlb Python package: round trips, planning on shared instances (every plan checked),
NumPy inputs, errors, the GIL, determinism, pictures."""

import json
import subprocess
import threading
import time

import numpy as np
import pytest

import trlb
from conftest import CORPUS, ROOT, trlb_pair

DEMO = ROOT / "examples" / "demo.json"


def disc_pair(**kw):
    """Two unit discs in a 10 x 4 workspace, moving right."""
    return trlb.Instance.from_arrays((10.0, 4.0), 1.0, [[2, 2, 0], [5, 2, 0]], [[5, 2, 0], [8, 2, 0]], **kw)


def solved_and_checked(inst, **kw):
    """Solves, asserts solved, and checks the plan in every accepted form."""
    r = trlb.solve(inst, **kw)
    assert r.status == "solved", (inst, r, r.message)
    assert r.solved and len(r) == len(r.actions) == r.stats["actions"]
    summary = trlb.check(inst, r)
    assert summary["actions"] == len(r.actions)
    assert summary["buffers"] == r.stats["buffers"] == sum(a[4] == "buffer" for a in r.actions)
    assert trlb.check(inst, r.to_json()) == summary
    assert trlb.check(inst, r.actions) == summary
    assert trlb.check(inst, r.actions_array) == summary
    return r


# ---- round trips ----


def test_instance_json_round_trip_is_exact():
    inst = trlb.Instance.from_file(DEMO)
    text = inst.to_json()
    again = trlb.Instance.from_json(text)
    assert again.to_json() == text
    assert again.ids == inst.ids and again.shapes == inst.shapes and again.name == inst.name
    assert np.array_equal(again.start, inst.start) and np.array_equal(again.goal, inst.goal)
    assert {s["kind"] for s in inst.shapes} == {"disc", "rectangle", "polygon"}


def test_from_arrays_round_trips_through_the_properties():
    inst = trlb.Instance.from_file(DEMO)
    rebuilt = trlb.Instance.from_arrays(
        inst.workspace, inst.shapes, inst.start, inst.goal, ids=inst.ids, name=inst.name
    )
    assert rebuilt.to_json() == inst.to_json()


def test_plan_json_round_trip_and_cli_check(tmp_path, cli):
    inst = trlb.Instance.from_file(DEMO)
    r = solved_and_checked(inst, seed=2)
    plan = tmp_path / "plan.json"
    plan.write_text(r.to_json())
    assert json.loads(r.to_json())["stats"]["planner"] == trlb.DEFAULT_PLANNER
    out = subprocess.run([cli, "check", str(DEMO), str(plan)], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert f"valid: {len(r.actions)} actions" in out.stdout


def test_trlb_pair_loads_from_one_or_two_arguments(source):
    start, goal = trlb_pair("0.3", 20, root=source)
    a = trlb.Instance.from_file(start, goal)
    b = trlb.Instance.from_file(f"{start}+{goal}")
    assert a.to_json() == b.to_json() and len(a) == 20
    assert a.name == "trlb:disks/D=0.3/n=20/0+1"


# ---- planning on shared instances, every plan checked ----


@pytest.mark.parametrize("density,n,first", [("0.3", 20, 0), ("0.3", 20, 2), ("0.5", 30, 0)])
def test_solves_shared_disc_pairs(source, density, n, first):
    inst = trlb.Instance.from_file(*trlb_pair(density, n, first, root=source))
    r = solved_and_checked(inst, seed=0, time_limit=30.0)
    assert r.stats["lower_bound"] <= len(r.actions)


def test_solves_shared_cuboid_pair_with_several_planners(source):
    inst = trlb.Instance.from_file(*trlb_pair("0.2", 10, 0, kind="cuboids", root=source))
    for planner in ["RBM-SP-BST", "TBM-SP-ST", "RO-SP-OS", "RBM-OPT-BST-PP"]:
        r = solved_and_checked(inst, planner=planner, seed=1, time_limit=30.0)
        assert r.stats["planner"] == planner


@pytest.mark.parametrize(
    "path",
    [
        "Klotski_blocks/Density=0.20/numObjs=10/0_10_0.20.json",
        "random_general/Density=0.20/numObjs=10/1_10_0.20.json",
        "YCB0/Density=0.00/numObjs=14/0_14_0.00.json",
        "thin_sticks/Density=0.25/numObjs=20/0_20_0.25.json",
    ],
)
def test_solves_shared_hetetoro_instances(bench, path):
    inst = trlb.Instance.from_file(bench / "hetetoro" / "instances" / path)
    solved_and_checked(inst, seed=0, time_limit=30.0)


@pytest.mark.parametrize(
    "path",
    sorted(str(p.relative_to(CORPUS)) for p in (CORPUS / "hetetoro" / "instances").rglob("*.json"))
    + sorted(str(p.relative_to(CORPUS)) for p in (CORPUS / "instances").glob("*.json")),
)
def test_solves_every_corpus_file(path):
    inst = trlb.Instance.from_file(CORPUS / path)
    solved_and_checked(inst, seed=0, time_limit=30.0)


def test_inspect_agrees_with_the_cli(source, cli):
    start, goal = trlb_pair("0.5", 30, root=source)
    facts = trlb.inspect(trlb.Instance.from_file(start, goal))
    out = subprocess.run([cli, "inspect", f"{start}+{goal}", "--json"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    expected = json.loads(out.stdout)
    for key, value in expected.items():
        got = facts[key]
        if key in ("edges", "components"):
            got = [list(x) for x in got]
        assert got == value, key
    assert facts["lower_bound"] >= facts["moving"]


def test_generate_by_spec_and_by_keywords():
    a = trlb.generate("rectangles:n=6:density=0.3:seed=4")
    b = trlb.generate(family="rectangles", n=6, density=0.3, seed=4)
    assert a.to_json() == b.to_json() and len(a) == 6
    assert a.name == "gen:rectangles:n=6:density=0.3:seed=4"
    assert abs(a.density - 0.3) < 1e-9
    c = trlb.generate(family="polygons", n=5, shapes=["L", "T"], seed=1)
    assert {s["kind"] for s in c.shapes} == {"polygon"}
    solved_and_checked(c, seed=0)


# ---- NumPy inputs and outputs ----


def test_numpy_arrays_of_any_numeric_dtype_are_accepted():
    start = np.array([[2, 2, 0], [5, 2, 0]], dtype=np.int32)
    goal = np.array([[5, 2, 0], [8, 2, 0]], dtype=np.float32)
    inst = trlb.Instance.from_arrays(np.array([10.0, 4.0]), [1.0, {"kind": "disc", "radius": 1}], start, goal)
    assert inst.start.dtype == np.float64 and inst.start.shape == (2, 3)
    assert np.array_equal(inst.start, start) and np.array_equal(inst.goal, goal)
    # A non-contiguous view (every other row) works too.
    big = np.zeros((4, 3))
    big[::2] = start
    assert np.array_equal(trlb.Instance.from_arrays((10, 4), 1.0, big[::2], goal).start, start)


def test_actions_array_matches_the_action_tuples():
    inst = trlb.Instance.from_file(DEMO)
    r = solved_and_checked(inst)
    arr = r.actions_array
    assert arr.shape == (len(r.actions), 5) and arr.dtype == np.float64
    for row, (obj, x, y, theta, kind) in zip(arr, r.actions):
        assert tuple(row) == (obj, x, y, theta, 1.0 if kind == "buffer" else 0.0)
    # A plan edited as an array is checked like any other.
    bad = arr.copy()
    bad[0, 1:4] = bad[-1, 1:4] if bad[0, 0] != bad[-1, 0] else bad[0, 1:4] + 100
    with pytest.raises(trlb.InvalidPlanError):
        trlb.check(inst, bad)


def test_rotated_shapes_from_arrays():
    rect = {"kind": "rectangle", "length": 3.0, "width": 1.0}
    ell = {"kind": "ellipse", "length": 2.0, "width": 1.0}
    inst = trlb.Instance.from_arrays(
        (10.0, 6.0), [rect, ell], np.array([[2, 1, 0], [6, 3, 0.3]]), np.array([[8, 3, np.pi / 2], [3, 4, 0.0]])
    )
    solved_and_checked(inst, seed=3)


# ---- bad inputs: ValueError naming the object, the CLI's messages ----


def test_overlap_names_both_objects():
    with pytest.raises(ValueError, match=r"objects 0 and 1 overlap in the start arrangement"):
        trlb.Instance.from_arrays((10, 4), 1.0, [[2, 2, 0], [2.5, 2, 0]], [[5, 2, 0], [8, 2, 0]])


def test_outside_names_the_object_by_id():
    with pytest.raises(ValueError, match=r"object 7: goal footprint sticks out of the workspace"):
        trlb.Instance.from_arrays((10, 4), 1.0, [[2, 2, 0], [5, 2, 0]], [[5, 2, 0], [9.5, 2, 0]], ids=[3, 7])


def test_bad_shape_names_the_object():
    with pytest.raises(ValueError, match=r'object 1 \(id 9\): shape: missing field "radius"'):
        trlb.Instance.from_arrays((10, 4), [1.0, {"kind": "disc"}], [[2, 2, 0], [5, 2, 0]], [[5, 2, 0], [8, 2, 0]], ids=[4, 9])
    with pytest.raises(ValueError, match=r"invalid instance: object 0: invalid disc: radius must be positive"):
        trlb.Instance.from_arrays((10, 4), -1.0, [[2, 2, 0]], [[5, 2, 0]])


def test_bad_arrays_are_value_errors():
    with pytest.raises(ValueError, match=r"start must be an \(n, 3\) array .*shape \[2, 2\]"):
        trlb.Instance.from_arrays((10, 4), 1.0, [[2, 2], [5, 2]], [[5, 2, 0], [8, 2, 0]])
    with pytest.raises(ValueError, match=r"start has 2 poses but goal has 1"):
        trlb.Instance.from_arrays((10, 4), 1.0, [[2, 2, 0], [5, 2, 0]], [[5, 2, 0]])
    with pytest.raises(ValueError, match=r"object 0: start pose has a non-finite number"):
        trlb.Instance.from_arrays((10, 4), 1.0, [[np.nan, 2, 0]], [[5, 2, 0]])


def test_json_errors_name_the_object():
    text = DEMO.read_text().replace('"radius"', '"radios"', 1)
    with pytest.raises(ValueError, match=r'object 0 \(id 0\): shape: .*"radius"'):
        trlb.Instance.from_json(text)
    with pytest.raises(ValueError, match=r"malformed JSON at line 1"):
        trlb.Instance.from_json("{")


def test_file_errors_are_the_cli_messages(bench, cli, tmp_path):
    # A published heteTORO file whose start arrangement overlaps, and a file that is not there.
    bad = bench / "hetetoro" / "instances" / "various_ellipses" / "Density=0.25" / "numObjs=40" / "0_40_0.25.json"
    for path in [bad, tmp_path / "missing.json"]:
        with pytest.raises(ValueError) as err:
            trlb.Instance.from_file(path)
        out = subprocess.run([cli, "inspect", str(path)], capture_output=True, text=True)
        assert out.returncode == 2
        assert out.stderr.strip() == f"trlb: {err.value}"
    assert "objects 18 and 39 overlap" in str(trlb_error(lambda: trlb.Instance.from_file(bad)))


def trlb_error(call):
    try:
        call()
    except ValueError as e:
        return e
    raise AssertionError("no ValueError")


def test_bad_plans():
    inst = disc_pair(ids=[10, 11])
    with pytest.raises(ValueError, match=r"action 0: unknown object id 99"):
        trlb.check(inst, [(99, 5, 2, 0)])
    with pytest.raises(ValueError, match=r'action 1: "kind" must be "goal", "buffer" or "handover"'):
        trlb.check(inst, [(11, 8, 2, 0, "goal"), (10, 5, 2, 0, "table")])
    with pytest.raises(ValueError, match=r"action 0: `to` must be \[x, y, theta\] of finite numbers"):
        trlb.check(inst, [(11, float("inf"), 2, 0)])
    # Moving 10 first collides with 11: the first bad action and its object are named.
    with pytest.raises(trlb.InvalidPlanError, match=r"invalid plan: action 0 \(object 10\): placed footprint overlaps object 11"):
        trlb.check(inst, [(10, 5, 2, 0), (11, 8, 2, 0)])
    with pytest.raises(trlb.InvalidPlanError, match=r"not at their goal"):
        trlb.check(inst, [(11, 8, 2, 0)])
    assert issubclass(trlb.InvalidPlanError, ValueError)
    # Kinds are inferred when left out.
    assert trlb.check(inst, [(11, 8, 2, 0), (10, 5, 2, 0)])["buffers"] == 0


def test_bad_solve_and_generate_arguments():
    inst = disc_pair()
    with pytest.raises(ValueError, match=r"XYZ"):
        trlb.solve(inst, planner="XYZ")
    with pytest.raises(ValueError, match=r"time_limit must be a positive number of seconds"):
        trlb.solve(inst, time_limit=0.0)
    # The CLI's rule (trlb_io::limit): from one nanosecond to 1e9 s, never a panic.
    for f in (trlb.solve, trlb.inspect):
        with pytest.raises(ValueError, match=r"^time_limit must be at most 1e9 seconds \(about 31 years\), got 1e300$"):
            f(inst, time_limit=1e300)
        with pytest.raises(ValueError, match=r"^time_limit must be at least 1e-9 seconds .*, got 1e-300$"):
            f(inst, time_limit=1e-300)
    assert trlb.solve(inst, time_limit=1e9).solved
    # Paper names carry no extension; ours are named.
    assert trlb.solve(inst, planner="RBM-SP-BST").stats["planner"] == "RBM-SP-BST"
    assert trlb.DEFAULT_PLANNER == "auto"
    assert trlb.solve(inst).stats["planner"] == "auto"
    assert trlb.solve(inst, planner="rbm-sp-bst-fb").stats["planner"] == "RBM-SP-BST+fallback"
    with pytest.raises(ValueError, match=r"invalid generator spec"):
        trlb.generate("discs:density=0.5")
    with pytest.raises(ValueError, match=r"unknown key"):
        trlb.generate(family="discs", n=5, colour="red")
    with pytest.raises(ValueError, match=r"not both"):
        trlb.generate("discs:n=5", n=5)


def test_negative_and_huge_integers_are_value_errors_with_the_cli_message():
    # Before, PyO3 raised OverflowError for a negative int where an unsigned one is taken.
    inst = disc_pair()
    plan = trlb.solve(inst)
    n = len(plan)
    for bad, message in [
        (lambda: trlb.solve(inst, seed=-1), "seed must be a non-negative integer, got the number -1"),
        (lambda: trlb.solve(inst, seed=2**64), f"seed must be at most {2**64 - 1}, got the number {2**64}"),
        (lambda: trlb.solve(inst, seed=1.5), "seed must be a non-negative integer, got the number 1.5"),
        (lambda: trlb.render_svg(inst, plan, step=-1), f"step -1 is out of range: the plan has {n} actions, so step is 0..={n}"),
        (lambda: trlb.render_svg(inst, plan, step=2**70), f"step {2**70} is out of range: the plan has {n} actions, so step is 0..={n}"),
        # The file reader's message for the same id (docs/formats.md), with the object.
        (lambda: swap(ids=[0, -1]), 'object 1: "id" must be a non-negative integer, got the number -1'),
    ]:
        with pytest.raises(ValueError) as err:
            bad()
        assert str(err.value) == message
    assert trlb.solve(inst, seed=2**64 - 1).solved
    assert swap(ids=[7, 2**64 - 1]).ids == [7, 2**64 - 1]


def test_no_plan_is_a_status_not_an_exception():
    # Two discs that must swap in a corridor just wide enough for one: no plan exists.
    inst = trlb.Instance.from_arrays((4.0, 2.0), 0.999, [[1, 1, 0], [3, 1, 0]], [[3, 1, 0], [1, 1, 0]])
    r = trlb.solve(inst, planner="RBM-SP-BST", time_limit=0.3)
    assert r.status == "time_limit" and not r.solved and r.actions == [] and len(r) == 0
    assert r.actions_array.shape == (0, 5)
    with pytest.raises(ValueError, match=r"no plan"):
        r.to_json()
    with pytest.raises(ValueError, match=r"holds no plan"):
        trlb.check(inst, r)
    # Without a plan the plan's figures are None (as in bench records), not -1.0 or zeros.
    for k in ("actions", "buffers", "running_buffer", "gap", "travel", "execution_time_s", "weighted_actions"):
        assert r.stats[k] is None, (k, r.stats[k])
    assert r.stats["proven_optimal"] is False and r.stats["improvements"] == []


# ---- the GIL ----


def test_solve_releases_the_gil():
    inst = trlb.Instance.from_arrays((4.0, 2.0), 0.999, [[1, 1, 0], [3, 1, 0]], [[3, 1, 0], [1, 1, 0]])
    window = {}

    def plan():
        window["enter"] = time.perf_counter()
        window["result"] = trlb.solve(inst, planner="RBM-SP-BST", time_limit=1.0)
        window["exit"] = time.perf_counter()

    ticks = []
    worker = threading.Thread(target=plan)
    worker.start()
    while worker.is_alive():
        ticks.append(time.perf_counter())  # pure Python: runs only while the GIL is free
    worker.join()
    assert window["result"].status == "time_limit"
    inside = [t for t in ticks if window["enter"] < t < window["exit"]]
    span = window["exit"] - window["enter"]
    # Holding the GIL, the solver would leave this thread at most a switch interval or two.
    assert len(inside) > 1000, len(inside)
    assert inside[-1] - inside[0] > 0.5 * span, (inside[-1] - inside[0], span)


# ---- determinism ----


def test_same_seed_same_plan():
    inst = trlb.generate("discs:n=30:density=0.5:seed=7")

    def plan(seed):
        r = trlb.solve(inst, planner="RBM-SP-BST", seed=seed, time_limit=30.0)
        assert r.status == "solved"
        trlb.check(inst, r)
        doc = json.loads(r.to_json())
        del doc["stats"]["time_s"]
        for step in doc["stats"]["improvements"]:
            del step["time_s"]
        return r.actions, doc

    first = plan(5)
    assert plan(5) == first
    assert trlb.generate("discs:n=30:density=0.5:seed=7").to_json() == inst.to_json()


# ---- pictures ----


def test_render_svg_is_the_cli_picture(tmp_path, cli):
    inst = trlb.Instance.from_file(DEMO)
    out = tmp_path / "inst.svg"
    done = subprocess.run([cli, "render", str(DEMO), "-o", str(out)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert trlb.render_svg(inst) == out.read_text() == inst._repr_svg_()

    r = solved_and_checked(inst)
    plan = tmp_path / "plan.json"
    plan.write_text(r.to_json())
    for extra, kw in [(["--step", "2"], {"step": 2}), ([], {})]:
        pic = tmp_path / "plan.svg"
        done = subprocess.run([cli, "render", str(DEMO), str(plan), *extra, "-o", str(pic)], capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        assert trlb.render_svg(inst, r, **kw) == pic.read_text()
    assert r._repr_svg_() == trlb.render_svg(inst, r)


def test_render_svg_options_and_errors():
    inst = trlb.Instance.from_file(DEMO)
    r = trlb.solve(inst)
    assert 'class="dependency"' in trlb.render_svg(inst, arrows=True)
    assert 'width="400"' in trlb.render_svg(inst, width=400)
    assert f"Action {len(r)}/{len(r)}" in trlb.render_svg(inst, r.actions, step=len(r))
    with pytest.raises(ValueError, match=r"step 99 is out of range: the plan has \d+ actions"):
        trlb.render_svg(inst, r, step=99)
    with pytest.raises(ValueError, match=r"step needs a plan"):
        trlb.render_svg(inst, step=1)
    with pytest.raises(ValueError, match=r"width must be between 64 and 8192"):
        trlb.render_svg(inst, width=10)


def test_package_surface_is_typed_and_documented():
    import importlib.resources as res

    files = {p.name for p in res.files("trlb").iterdir()}
    assert {"__init__.pyi", "py.typed"} <= files
    for name in trlb.__all__:
        obj = getattr(trlb, name)
        if callable(obj):
            assert obj.__doc__ and len(obj.__doc__) > 20, name
    assert trlb.DEFAULT_PLANNER == trlb.solve(disc_pair()).stats["planner"]
    assert repr(disc_pair(name="two")).startswith("Instance(name='two', objects=2")


def test_example_script_plans_checks_and_draws(tmp_path):
    import sys

    out = tmp_path / "demo.svg"
    done = subprocess.run(
        [sys.executable, str(ROOT / "examples" / "python_demo.py"), "-o", str(out)],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    assert "checked valid" in done.stdout
    assert out.read_text().startswith("<svg")
    inst = trlb.Instance.from_file(*trlb_pair("0.5", 30))
    assert trlb.check(inst, (tmp_path / "demo.json").read_text())["actions"] > 30


def test_docstring_example_runs_and_stubs_declare_every_public_name():
    import ast
    import doctest
    import importlib.resources as res

    outcome = doctest.testmod(trlb)
    assert outcome.attempted > 0 and outcome.failed == 0
    stub = ast.parse(res.files("trlb").joinpath("__init__.pyi").read_text())
    declared = {n.name for n in stub.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    declared |= {n.target.id for n in stub.body if isinstance(n, ast.AnnAssign)}
    assert set(trlb.__all__) <= declared, set(trlb.__all__) - declared
    methods = {n.name: {m.name for m in n.body if isinstance(m, ast.FunctionDef)} for n in stub.body if isinstance(n, ast.ClassDef)}
    for cls in (trlb.Instance, trlb.SolveResult):
        public = {m for m in dir(cls) if not m.startswith("__")}
        assert public <= methods[cls.__name__], public - methods[cls.__name__]


def test_stats_report_the_peak_resident_memory_but_plan_files_do_not():
    import sys

    done = trlb.solve(disc_pair())
    peak = done.stats["peak_rss_bytes"]
    if sys.platform.startswith("linux"):
        # The whole interpreter's high-water mark: at least a few MiB, far below 4 GiB.
        assert isinstance(peak, int) and (1 << 20) < peak < (4 << 30), peak
        # Reported for runs without a plan too (this dense pair takes BST far longer than
        # 50 ms); a high-water mark never decreases.
        hard = trlb.Instance.from_file(*trlb_pair("0.5", 5, first=4))
        cut = trlb.solve(hard, planner="RBM-SP-BST", time_limit=0.05)
        assert cut.status == "time_limit", cut.status
        assert cut.stats["peak_rss_bytes"] >= peak
    else:
        assert peak is None or peak > 0
    assert "peak_rss_bytes" not in json.loads(done.to_json())["stats"]


def swap(**kw):
    """Two unit discs swapping places in a 10 x 6 workspace."""
    return trlb.Instance.from_arrays((10, 6), 1.0, [[3, 3, 0], [7, 3, 0]], [[7, 3, 0], [3, 3, 0]], **kw)


def test_weights_choose_the_object_that_waits():
    for weights in ([10, 1], np.array([1.0, 10.0])):
        inst = swap(weights=weights)
        assert inst.weights == [float(w) for w in weights]
        r = trlb.solve(inst, planner="auto@weighted", seed=0)
        light = int(np.argmin(weights))
        assert [a[0] for a in r.actions if a[4] == "buffer"] == [light]
        assert r.stats["weighted_actions"] == 12.0
        # Weights reach the file format and back.
        assert trlb.Instance.from_json(inst.to_json()).weights == inst.weights
    assert swap().weights == [1.0, 1.0]


# The reach fields of the default robot (docs/formats.md, "Reach").
WHOLE_TABLE = {"base": (5.0, 0.0), "reach": "table", "gripper": {"kind": "suction"}, "arm_separation": 0.5}


def test_robot_model_from_a_dict():
    inst = swap(robot={"home": (0, 0), "speed": 2, "pick_time": 0.5})
    heights = {"table_top": 0.0, "clearance": 0.5}  # the defaults: 5 % of the longer side 10
    times = {"place_time": 1.0, "handover_time": 1.0}  # the defaults
    assert inst.robot == {"home": (0.0, 0.0), "speed": 2.0, "pick_time": 0.5, **times, **heights, **WHOLE_TABLE}
    assert swap().robot == {"home": (5.0, 0.0), "speed": 0.5, "pick_time": 1.0, **times, **heights, **WHOLE_TABLE}
    # The duration of a direct transfer between two arms, read and written like the others.
    slow = swap(robot={"handover_time": 2.5})
    assert slow.robot["handover_time"] == 2.5
    assert '"handover_time": 2.5' in slow.to_json()
    assert trlb.Instance.from_json(slow.to_json()).robot["handover_time"] == 2.5
    with pytest.raises(ValueError, match="handover time -1 must be finite and at least 0"):
        swap(robot={"handover_time": -1})
    r = trlb.solve(inst, seed=0)
    t = r.stats["travel"]
    assert abs(r.stats["execution_time_s"] - (t / 2 + 1.5 * len(r))) < 1e-9
    assert '"robot"' in inst.to_json()


def test_the_unit_gives_the_default_speed_and_without_it_no_time_is_invented():
    plain = swap()
    assert plain.unit is None
    r = trlb.solve(plain, seed=0)
    assert r.stats["travel"] > 0 and r.stats["execution_time_s"] is None
    with pytest.raises(ValueError, match=r"optimises execution time, which needs the robot's speed"):
        trlb.solve(plain, planner="auto@time")
    cm = swap(unit="cm")
    assert cm.unit == "cm" and cm.robot["speed"] == 50.0
    r = trlb.solve(cm, seed=0)
    t = r.stats["travel"]
    assert abs(r.stats["execution_time_s"] - (t / 50 + 2 * len(r))) < 1e-9
    assert '"unit": "cm"' in cm.to_json()
    assert trlb.Instance.from_json(cm.to_json()).unit == "cm"
    half_mm = plain.with_unit(0.0005)
    assert half_mm.unit == 0.0005 and half_mm.robot["speed"] == 1000.0
    assert half_mm.with_unit(None).unit is None
    # A speed given is in the instance's unit per second, never converted.
    assert swap(unit="mm", robot={"speed": 2}).robot["speed"] == 2.0
    for bad, says in (("furlong", "unknown unit"), (-1, "between 1e-12 and 1e12"), ([1], "got list")):
        with pytest.raises(ValueError, match=says):
            swap(unit=bad)


@pytest.mark.parametrize(
    "kw, says",
    [
        ({"weights": [1, 0]}, "object 1: weight 0 is invalid: it must be positive and finite"),
        ({"weights": [1, float("nan")]}, "object 1: weight NaN is invalid"),
        ({"weights": [1, 2, 3]}, "weights must be a sequence of 2 numbers (one per object), got shape [3]"),
        ({"weights": "heavy"}, "weights must be a sequence of 2 numbers"),
        ({"robot": {"speed": -1}}, "robot: speed -1 must be positive and finite"),
        ({"robot": {"place_time": -2}}, "robot: place time -2 must be finite and at least 0"),
        ({"robot": {"home": 3}}, 'robot: "home" must be [x, y]'),
        ({"robot": {"sped": 1}}, 'robot: unknown field "sped"'),
        ({"robot": {"speed": "fast"}}, 'robot: "speed" must be a number'),
        ({"robot": {"base": [0, 0], "reach": {"max": 7}}}, "object 1: start pose (7, 3) is out of the robot's reach by 0.615773"),
        ({"robot": {"reach": {"min": 3}}}, 'robot: "reach": missing field "max"'),
        ({"robot": {"reach": {"polygon": [[0, 0], [1, 0]]}}}, '"points" must have at least 3 vertices, got 2'),
        ({"robot": {"gripper": {"kind": "parallel", "opening": 1.5}}}, "object 0: disc 2 wide at its narrowest is too wide for the parallel gripper's opening 1.5"),
        ({"robot": {"gripper": "hand"}}, 'robot: "gripper": unknown kind "hand"'),
    ],
)
def test_bad_weights_and_robots_are_value_errors(kw, says):
    with pytest.raises(ValueError) as e:
        swap(**kw)
    assert says in str(e.value), str(e.value)


def test_a_reach_keeps_every_pose_reachable_and_check_refuses_one_out_of_reach():
    # The robot at the corner (0, 0) reaches 8 around it: (7, 3) is in, the top right is not.
    robot = {"base": [0, 0], "reach": {"max": 8}, "gripper": {"kind": "parallel", "opening": 2}}
    inst = swap(robot=robot)
    assert inst.robot["reach"] == {"min": 0.0, "max": 8.0}
    assert inst.robot["gripper"] == {"kind": "parallel", "opening": 2.0}
    again = trlb.Instance.from_json(inst.to_json())
    assert again.robot == inst.robot
    for planner in ("auto", "RBM-SP-BST", "fmRS-BiRRT", "MCTS"):
        r = trlb.solve(inst, planner=planner, seed=0)
        assert r.status == "solved", planner
        assert all(np.hypot(a[1], a[2]) <= 8 + 1e-9 for a in r.actions), (planner, r.actions)
        trlb.check(inst, r.actions)
    # The plan through a buffer at (9, 5), valid on the whole table, is out of reach here.
    plan = [(1, 9.0, 5.0, 0.0, "buffer"), (0, 7.0, 3.0, 0.0, "goal"), (1, 3.0, 3.0, 0.0, "goal")]
    assert trlb.check(swap(), plan)["buffers"] == 1
    with pytest.raises(trlb.InvalidPlanError) as e:
        trlb.check(inst, plan)
    assert "action 0 (object 1): pose (9, 5) is out of the robot's reach by 2.295630" in str(e.value)


def test_several_arms_go_through_the_dict_as_through_the_file():
    # Two arms on the 10 x 6 table, each reaching its half and a strip of 2 in the middle.
    left = {"base": [0, 3], "reach": {"polygon": [[0, 0], [6, 0], [6, 6], [0, 6]]}}
    right = {"base": [10, 3], "home": [10, 0], "reach": {"polygon": [[4, 0], [10, 0], [10, 6], [4, 6]]}, "speed": 2}
    inst = swap(robot={"arms": [left, right], "arm_separation": 1})
    r = inst.robot
    assert "base" not in r and "reach" not in r and r["arm_separation"] == 1.0
    assert r["arms"][1] == {"base": [10.0, 3.0], "home": [10.0, 0.0], "reach": {"polygon": [[4.0, 0.0], [10.0, 0.0], [10.0, 6.0], [4.0, 6.0]]}, "speed": 2.0}
    assert inst.with_robot(r).robot == r
    assert trlb.Instance.from_json(inst.to_json()).robot == r
    with pytest.raises(ValueError) as e:
        swap(robot={"arms": [left], "reach": "table"})
    assert 'robot: "reach" cannot go with "arms"' in str(e.value)
    with pytest.raises(ValueError) as e:
        swap(robot={"arms": [left, {"reach": "table"}]})
    assert 'robot: arm 1: missing field "base"' in str(e.value)
    # Only the left arm: the start (7, 3) is out of its reach.
    with pytest.raises(ValueError) as e:
        swap(robot={"arms": [left]})
    assert "object 1: start pose (7, 3) is out of the robot's reach by 1.000000" in str(e.value)


def test_ctrl_c_interrupts_a_long_solve_within_half_a_second():
    # `auto` on a dense 60-disc table improves for its whole 10 s limit unless interrupted.
    import os
    import signal

    inst = trlb.generate("discs:n=60:density=0.6")
    sent = []

    def interrupt():
        time.sleep(0.3)
        sent.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)

    t = threading.Thread(target=interrupt)
    t.start()
    with pytest.raises(KeyboardInterrupt):
        trlb.solve(inst, time_limit=10.0)
    raised = time.monotonic()
    t.join()
    assert sent and raised - sent[0] < 0.5, f"KeyboardInterrupt {raised - sent[0]:.3f} s after SIGINT"
    # The binding is usable afterwards: the next solve runs normally.
    assert trlb.solve(inst, time_limit=0.5, first_plan=True).status in ("solved", "time_limit")


def test_optimal_planner_reports_its_claims():
    inst = trlb.generate("discs:n=6:density=0.3:seed=2")
    r = solved_and_checked(inst, planner="optimal", seed=0, time_limit=60.0)
    assert r.stats["planner"] == "optimal"
    assert r.stats["optimal_among_candidates"] is True
    assert r.stats["candidate_lower_bound"] == r.stats["actions"] == len(r.actions)
    assert isinstance(r.stats["candidate_level"], int)
    with pytest.raises(ValueError, match="at most 16 objects; the instance has 17"):
        trlb.solve(trlb.generate("discs:n=17:density=0.3:seed=0"), planner="optimal")


def test_auto_carries_the_optimal_search_claim():
    # 5 discs at density 0.5: auto's 7 actions stand against a lower bound of 6, and its
    # optimal-search step proves no plan over its candidates shorter (issue 28).
    inst = trlb.generate("discs:n=5:density=0.5:seed=7")
    r = solved_and_checked(inst, planner="auto", seed=0, time_limit=60.0)
    assert (r.stats["actions"], r.stats["lower_bound"]) == (7, 6)
    assert r.stats["optimal_among_candidates"] is True
    assert r.stats["candidate_lower_bound"] == r.stats["actions"]
    assert r.stats["candidate_level"] == 3
    with pytest.raises(ValueError, match="optimal minimises actions, not weighted actions"):
        trlb.solve(inst, planner="optimal@weighted")


def test_heights_and_the_robot_table_are_read_checked_and_kept():
    inst = trlb.Instance.from_arrays((10, 6), 1.0, [[3, 3, 0], [7, 3, 0]], [[7, 3, 0], [3, 3, 0]], heights=[0.5, None])
    assert inst.heights == [0.5, 1.0]  # the default: half of the disc's diameter
    assert '"height": 0.5' in inst.to_json() and inst.to_json().count('"height": ') == 2  # + the workspace's
    raised = inst.with_robot({"table_top": 0.7, "clearance": 0.2})
    assert (raised.robot["table_top"], raised.robot["clearance"]) == (0.7, 0.2)
    assert inst.robot["clearance"] == 0.5  # 5 % of the longer side
    with pytest.raises(ValueError, match="object 0: height -1 is invalid: it must be positive and finite"):
        trlb.Instance.from_arrays((10, 6), 1.0, [[3, 3, 0]], [[7, 3, 0]], heights=[-1])
    with pytest.raises(ValueError, match="robot: clearance 0 must be positive"):
        inst.with_robot({"clearance": 0})
    # The trajectory's last time is the plan's execution time.
    with pytest.raises(ValueError, match="neither a unit nor a speed"):
        trlb.trajectory(raised, trlb.solve(raised), 0.1)
    raised = raised.with_unit(0.1)  # decimetres: the default speed is 0.5 m/s, a known time
    result = trlb.solve(raised)
    motion = json.loads(trlb.trajectory(raised, result, 0.1))
    assert motion["execution_time_s"] == result.stats["execution_time_s"] == motion["end"]["t"]
    assert motion["travel_height_m"] == pytest.approx(0.1 * (0.7 + 1.0 + 0.2))


# ---- schedules over several arms (issue 30) ----


def test_a_single_arm_result_has_no_schedule():
    inst = trlb.Instance.from_arrays((10.0, 6.0), 1.0, [[3, 3, 0], [6, 3, 0]], [[6, 3, 0], [3, 3, 0]])
    r = trlb.solve(inst, seed=0, time_limit=10.0)
    assert r.solved and r.schedule is None and r.makespan is None
    assert "schedule" not in json.loads(r.to_json())
    unsolved = trlb.Instance.from_arrays((4.0, 2.0), 0.999, [[1, 1, 0], [3, 1, 0]], [[3, 1, 0], [1, 1, 0]])
    r = trlb.solve(unsolved, planner="RBM-SP-BST", time_limit=0.2)
    assert not r.solved and r.schedule is None and r.makespan is None


def test_a_two_arm_result_carries_the_schedule_of_its_plan_file(tmp_path, cli):
    path = tmp_path / "two-sided.json"
    subprocess.run(
        [cli, "generate", "discs:n=10:density=0.2", "--arms", "two-sided:o=0.5", "-o", str(path)],
        check=True,
        capture_output=True,
    )
    inst = trlb.Instance.from_json(path.read_text())
    r = trlb.solve(inst, seed=0, time_limit=10.0)
    assert r.solved
    schedule = r.schedule
    assert isinstance(schedule, list) and len(schedule) == len(r.actions)
    plan = json.loads(r.to_json())
    for d, a in zip(schedule, plan["actions"]):
        assert set(d) == {"arm", "start", "end", "handoff", "retreat"}
        assert (d["arm"], d["start"], d["end"], d["handoff"]) == (a["arm"], a["start"], a["end"], a.get("handoff", False))
        assert d["retreat"] == a.get("retreat", False)
        assert d["arm"] in (0, 1) and d["end"] > d["start"] >= 0.0
    assert r.makespan == plan["schedule"]["makespan"]
    assert r.makespan >= max(d["end"] for d in schedule)
    # The plan file checks, schedule included, with the CLI.
    plan_path = tmp_path / "plan.json"
    plan_path.write_text(r.to_json())
    out = subprocess.run([cli, "check", str(path), str(plan_path)], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert "schedule (" in out.stdout
