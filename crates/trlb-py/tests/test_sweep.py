"""The Ray runner (trlb.sweep): the same runs and records as `trlb bench`, its file rules, and
a clear error without Ray. Ray tests skip when Ray is not installed, unless
TRLB_REQUIRE_RAY=1 (set by .ci/run, which installs it)."""

import json
import os
import subprocess
import sys

import pytest

import trlb
from trlb import _trlb
from trlb import sweep as trlb_sweep

#: 2 counts x 2 instances x 2 planners x 2 seeds = 16 runs, as in the CLI's bench tests.
SETS = ["discs:n=6,10:density=0.4"]
ARGS = dict(planners="RBM-SP-BST,RO-SP-OS", seeds="0..2", instances=2, time_limit=5.0)
CLI_ARGS = ["--planners", "RBM-SP-BST,RO-SP-OS", "--seeds", "0..2", "--instances", "2", "--time-limit", "5"]

#: Fields that differ from run to run or machine to machine (the rest must be equal).
VOLATILE = {"time_s", "peak_rss_bytes", "host"}


def by_key(path):
    out = {}
    for line in open(path, encoding="utf-8"):
        r = json.loads(line)
        key = (r["instance_hash"], r["planner"], r["seed"])
        assert key not in out, f"{key} twice in {path}"
        out[key] = {k: v for k, v in r.items() if k not in VOLATILE}
        # The improvement trace's times are measurements too.
        out[key]["improvements"] = [{k: v for k, v in i.items() if k != "time_s"} for i in r.get("improvements", [])]
    return out


@pytest.fixture(scope="module")
def ray():
    if os.environ.get("TRLB_REQUIRE_RAY") == "1":
        import ray  # noqa: F401 (must be there)
    ray = pytest.importorskip("ray", reason="Ray is not installed (pip install 'trlb[ray]'); TRLB_REQUIRE_RAY=1 makes this a failure")
    # One local cluster of 2 CPUs for the module: run() uses a connection it finds open.
    ray.init(num_cpus=2, include_dashboard=False)
    yield ray
    ray.shutdown()


def test_a_sweep_through_ray_gives_the_records_of_trlb_bench(ray, cli, tmp_path):
    mine, theirs = tmp_path / "ray.jsonl", tmp_path / "cli.jsonl"
    res = trlb_sweep.run(SETS, mine, **ARGS)
    assert res.new_runs == 16 and res.internal_errors == 0 and len(res.records) == 16
    p = subprocess.run([cli, "bench", *SETS, *CLI_ARGS, "--jobs", "2", "-q", "-o", str(theirs)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert by_key(mine) == by_key(theirs)
    for r in res.records:
        assert r["host"] == _trlb.host_name()
    # The same summary, but for the time columns (first plan s, median s, mean s).
    strip = lambda t: ["|".join(c[:6] + c[9:]) for c in (l.split("|") for l in t.splitlines())]  # noqa: E731
    assert strip(res.summary) == strip(p.stdout)
    # trlb bench reads the file: its summary-only mode and --merge with the CLI's own file.
    merged = tmp_path / "merged.jsonl"
    m = subprocess.run([cli, "bench", "-q", "--merge", str(merged), str(mine), str(theirs)], capture_output=True, text=True)
    assert m.returncode == 0, m.stderr
    assert "dropping 16 repeated run(s)" in m.stderr
    assert by_key(merged) == by_key(theirs)


def test_resume_skips_finished_runs_drops_a_torn_line_and_refuses_foreign_files(ray, tmp_path):
    out = tmp_path / "runs.jsonl"
    first = trlb_sweep.run(SETS, out, **ARGS)
    again = trlb_sweep.run(SETS, out, resume=True, **ARGS)
    assert again.new_runs == 0 and len(again.records) == 16
    with pytest.raises(ValueError, match="already holds 16 runs: pass --resume"):
        trlb_sweep.run(SETS, out, **ARGS)
    # Killed while writing: the last line torn; resume redoes exactly that run.
    text = out.read_text(encoding="utf-8").splitlines()
    out.write_text("\n".join(text[:-1]) + "\n" + text[-1][:25], encoding="utf-8")
    res = trlb_sweep.run(SETS, out, resume=True, **ARGS)
    assert res.new_runs == 1
    assert len(by_key(out)) == 16
    assert {k: v["actions"] for k, v in by_key(out).items()} == {
        (r["instance_hash"], r["planner"], r["seed"]): r["actions"] for r in first.records
    }
    notes = tmp_path / "notes.txt"
    notes.write_text("my notes\n", encoding="utf-8")
    with pytest.raises(ValueError, match="line 1 is not a trlb bench record"):
        trlb_sweep.run(SETS, notes, resume=True, **ARGS)
    assert notes.read_text(encoding="utf-8") == "my notes\n"


def test_shards_through_ray_are_disjoint_and_make_the_sweep(ray, tmp_path):
    whole = by_key_of(trlb_sweep.run(SETS, tmp_path / "all.jsonl", **ARGS))
    parts = [by_key_of(trlb_sweep.run(SETS, tmp_path / f"s{i}.jsonl", shard=f"{i}/3", **ARGS)) for i in (1, 2, 3)]
    assert sum(len(p) for p in parts) == len(whole) == 16
    union = {}
    for p in parts:
        union.update(p)
    assert union == whole


def by_key_of(res):
    return {(r["instance_hash"], r["planner"], r["seed"]): r["actions"] for r in res.records}


def test_the_command_line_runs_through_ray_and_exits_like_trlb(ray, tmp_path):
    out = tmp_path / "cmd.jsonl"
    cmd = [sys.executable, "-m", "trlb.sweep", *SETS, *CLI_ARGS, "--jobs", "2", "-q", "-o", str(out)]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    assert p.stdout.startswith("| class | D | n | planner |") and len(by_key(out)) == 16
    bad = subprocess.run([*cmd[:3], "discs:n=5", "--planners", "XYZ", "-o", str(tmp_path / "x.jsonl")], capture_output=True, text=True)
    assert bad.returncode == 2 and bad.stderr.startswith("trlb: ") and "XYZ" in bad.stderr
    assert not (tmp_path / "x.jsonl").exists()


def test_without_ray_asking_for_the_runner_says_how_to_get_it(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # `import ray` raises ImportError
    with pytest.raises(trlb_sweep.RayMissingError, match=r"pip install 'trlb\[ray\]'"):
        trlb_sweep.run(SETS, tmp_path / "r.jsonl", **ARGS)
    assert isinstance(trlb_sweep.RayMissingError("x"), ImportError)
    assert not (tmp_path / "r.jsonl").exists()
    # The rest of the package works without it.
    assert trlb.solve(trlb.generate("discs:n=5:seed=1"), time_limit=5.0).solved
    code = "import sys; sys.modules['ray'] = None; from trlb.sweep import main; sys.exit(main(sys.argv[1:]))"
    p = subprocess.run([sys.executable, "-c", code, "discs:n=5", "-o", str(tmp_path / "c.jsonl")], capture_output=True, text=True)
    assert p.returncode == 3
    assert "needs Ray" in p.stderr and "pip install 'trlb[ray]'" in p.stderr
    # Bad arguments are exit 2 for themselves, checked before Ray is needed (before, exit 3
    # "needs Ray" hid them).
    for bad, message in [
        (["discs:n=5:colour=red"], "unknown key"),
        (["discs:n=5", "--time-limit", "1e300"], "--time-limit must be at most 1e9 seconds"),
        (["discs:n=5", "--planners", "XYZ"], "XYZ"),
        (["discs:n=5", "--shard", "4/3"], "shard: expected I/N"),
    ]:
        p = subprocess.run([sys.executable, "-c", code, *bad, "-o", str(tmp_path / "b.jsonl")], capture_output=True, text=True)
        assert p.returncode == 2, (bad, p.stderr)
        assert message in p.stderr and "needs Ray" not in p.stderr, (bad, p.stderr)
    assert not (tmp_path / "b.jsonl").exists()


def test_runs_and_shards_come_from_the_extension_as_trlb_bench_plans_them():
    sw = _trlb.Sweep(SETS, ["RBM-SP-BST", "RO-SP-OS"], "0..2", 2)
    assert len(sw.instances) == 4 and sw.planners == ["RBM-SP-BST", "RO-SP-OS"]
    assert all(len(i.hash) == 16 and i.class_name == "discs" for i in sw.instances)
    everything = sw.runs()
    assert everything["total"] == 16 and len(everything["todo"]) == 16
    shares = [sw.runs(f"{i}/3")["todo"] for i in (1, 2, 3)]
    assert sorted(r for s in shares for r in s) == sorted(everything["todo"])
    assert all(sw.runs(f"{i}/3")["elsewhere"] == 16 - len(shares[i - 1]) for i in (1, 2, 3))
    for bad in ["0/3", "4/3", "x"]:
        with pytest.raises(ValueError, match="^shard: expected I/N"):
            sw.runs(bad)
    with pytest.raises(ValueError, match="XYZ"):
        _trlb.Sweep(SETS, ["XYZ"])
    with pytest.raises(ValueError, match="^seeds: seed 1 is given twice"):
        _trlb.Sweep(SETS, None, "1,1")
    # A BenchInstance pickles as its text and keeps its key.
    import pickle

    b = sw.instances[0]
    c = pickle.loads(pickle.dumps(b))
    assert (c.hash, c.label, c.set, c.class_name) == (b.hash, b.label, b.set, b.class_name)
    assert c.instance.to_json() == b.instance.to_json()


def test_the_time_limit_policy_and_the_record_come_from_the_extension():
    # The rule of `trlb bench --time-limit`, not a Python copy of it.
    assert trlb_sweep.MAX_TIME_LIMIT_S == _trlb.MAX_TIME_LIMIT_S == 1e9
    assert _trlb._check_time_limit("--time-limit", 2.5) == 2.5
    for bad in [0.0, -1.0, float("nan"), float("inf")]:
        with pytest.raises(ValueError, match="^--time-limit must be a positive number of seconds"):
            _trlb._check_time_limit("--time-limit", bad)
    with pytest.raises(ValueError, match=r"^--time-limit must be at most 1e9 seconds"):
        trlb_sweep._check_time_limit(2e9)
    # A record names the run its result is of; a result of another run is refused.
    b = _trlb.Sweep(SETS, None, "0", 1).instances[0]
    res = trlb.solve(b.instance, "RBM-SP-BST", 3, 5.0)
    assert json.loads(b.record("RBM-SP-BST", 3, 5.0, res))["seed"] == 3
    with pytest.raises(ValueError, match=r"is of planner RBM-SP-BST with seed 3, not of the run named \(planner RBM-SP-BST, seed 4\)"):
        b.record("RBM-SP-BST", 4, 5.0, res)
