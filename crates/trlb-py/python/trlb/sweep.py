"""Sweeps through Ray: the runs of ``trlb bench``, each a Ray task, with the same records.

``python -m trlb.sweep SETS... -o RUNS.jsonl`` takes the set, planner, seed, instance and
limit arguments of ``trlb bench`` and does the same runs (the same keys: instance content,
planner, seed), each as a Ray task on the cluster ``--address`` names (default: a local one)
calling :func:`trlb.solve`. The driver receives each record as its task ends and appends it to
OUTPUT as one JSON line, with the rules of ``trlb bench``: ``--resume`` skips the runs already
there, a torn last line and repeated keys are dropped, a file of foreign lines is refused. The
file is a ``trlb bench`` output: ``trlb bench -o RUNS.jsonl`` summarises it, ``trlb bench
--merge`` merges it with shard files, ``--plot`` draws it. Each record names its ``host``
(the worker's machine), which is not part of the key.

From Python: ``trlb.sweep.run(["discs:n=10..50/10:density=0.5"], "runs.jsonl", seeds="0..5")``.

Ray is optional (``pip install 'trlb[ray]'``); without it :func:`run` raises
:class:`RayMissingError` saying how to get it, and the rest of the package works as before.
Everything a record holds (set expansion, keys, shards, the record's fields, the summary) comes
from the extension, which shares that code with ``trlb bench``.
"""

import argparse
import json
import os
import sys
import time
from dataclasses import dataclass, field
from typing import Any, Dict, Iterable, List, Optional, Sequence, Union

from . import _trlb

__all__ = ["RayMissingError", "SweepResult", "run", "main"]

#: Largest accepted time limit, seconds (the policy of ``trlb bench --time-limit``, from the
#: extension).
MAX_TIME_LIMIT_S = _trlb.MAX_TIME_LIMIT_S

#: Instances a worker keeps parsed between tasks (each is fetched from the object store once).
_CACHE_SIZE = 256

_RAY_HINT = "the Ray runner needs Ray, which is not installed: pip install 'trlb[ray]' (or: pip install ray)"


class RayMissingError(ImportError):
    """Ray is not installed; the message says how to install it."""


@dataclass
class SweepResult:
    """What :func:`run` returns: every record of OUTPUT (the runs kept and the new ones) as
    dicts, the summary table ``trlb bench`` prints for them, and the number of new runs
    that hit an internal error (recorded with status ``"error"``)."""

    records: List[Dict[str, Any]] = field(default_factory=list)
    summary: str = ""
    internal_errors: int = 0
    new_runs: int = 0


def _import_ray():
    try:
        import ray  # noqa: PLC0415 (optional dependency)
    except ImportError as e:
        raise RayMissingError(_RAY_HINT) from e
    return ray


# --- worker side ------------------------------------------------------------------------

_instances: Dict[str, Any] = {}


def _run_one(key: str, box: list, planner: str, seed: int, time_limit: float) -> str:
    """One run in a Ray worker: ``solve`` and the record line. ``box`` holds the instance's
    object reference (inside a list, so Ray does not fetch it when this worker already has
    the instance parsed)."""
    inst = _instances.get(key)
    if inst is None:
        import ray  # noqa: PLC0415

        inst = ray.get(box[0])
        if len(_instances) >= _CACHE_SIZE:
            _instances.pop(next(iter(_instances)))
        _instances[key] = inst
    t0 = time.perf_counter()
    try:
        result = _trlb.solve(inst.instance, planner, seed, time_limit)
    except RuntimeError as e:  # an internal error of the planner: recorded, not raised
        return inst.record(planner, seed, time_limit, error=str(e), time_s=time.perf_counter() - t0)
    return inst.record(planner, seed, time_limit, result)


# --- driver side ------------------------------------------------------------------------


def _note(msg: str) -> None:
    print(f"trlb: {msg}", file=sys.stderr, flush=True)


def _rewrite(path: str, lines: Sequence[str]) -> None:
    """Replaces ``path`` with ``lines`` atomically (temporary file beside it, synced, renamed)."""
    tmp = f"{path}.{os.getpid()}.tmp-trlb"
    with open(tmp, "wb") as f:
        f.write("".join(line + "\n" for line in lines).encode())
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


class _Appender:
    """Appends whole lines, each with one ``write`` in append mode (as ``trlb bench``)."""

    def __init__(self, path: str):
        self.path = path
        self.fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)

    def write(self, line: str) -> None:
        data = (line + "\n").encode()
        while data:  # a regular file takes it whole; a short write is continued
            data = data[os.write(self.fd, data) :]

    def close(self) -> None:
        os.fsync(self.fd)
        os.close(self.fd)


class _Progress:
    """A one-line progress bar on standard error (only on a terminal, as ``trlb bench``)."""

    def __init__(self, total: int, quiet: bool):
        self.total, self.done, self.start = total, 0, time.monotonic()
        self.on = not quiet and sys.stderr.isatty() and total > 0
        self.last = 0.0

    def step(self, message: str) -> None:
        self.done += 1
        now = time.monotonic()
        if not self.on or (now - self.last < 0.1 and self.done < self.total):
            return
        self.last = now
        elapsed = now - self.start
        eta = elapsed / self.done * (self.total - self.done)
        filled = 30 * self.done // self.total
        hms = lambda s: time.strftime("%H:%M:%S", time.gmtime(s))  # noqa: E731
        line = f"{'#' * filled}{'-' * (30 - filled)} {self.done}/{self.total} runs  {hms(elapsed)} (eta {hms(eta)})  {message[-60:]}"
        sys.stderr.write("\r\x1b[2K" + line)
        sys.stderr.flush()

    def close(self) -> None:
        if self.on:
            sys.stderr.write("\r\x1b[2K")
            sys.stderr.flush()


def _list(x: Union[str, Iterable[Any], None], what: str) -> Optional[List[str]]:
    if x is None:
        return None
    if isinstance(x, str):
        return [p for p in x.split(",") if p] or None
    return [str(p) for p in x]


def _check_time_limit(t: float) -> float:
    """The limit as ``trlb bench --time-limit`` accepts it (the check is the extension's)."""
    try:
        t = float(t)
    except (TypeError, ValueError):
        raise ValueError(f"--time-limit must be a positive number of seconds, got {t!r}") from None
    # The rule of `trlb bench --time-limit` (trlb_io::limit), from the extension.
    return _trlb._check_time_limit("--time-limit", t)


def _refuse_inputs(output: str, instances) -> None:
    if not os.path.exists(output):
        return
    for inst in instances:
        for f in inst.files:
            if os.path.exists(f) and os.path.samefile(f, output):
                raise ValueError(f"{output} is also an input ({f}): refusing to overwrite it")


def run(
    sets: Sequence[str],
    output: Union[str, "os.PathLike[str]"],
    *,
    planners: Union[str, Sequence[str], None] = None,
    seeds: Union[str, Iterable[int]] = "0",
    instances: Optional[int] = None,
    time_limit: float = 10.0,
    shapes: Optional[Union[str, "os.PathLike[str]"]] = None,
    resume: bool = False,
    overwrite: bool = False,
    shard: Optional[str] = None,
    address: Optional[str] = None,
    num_cpus: Optional[int] = None,
    quiet: bool = True,
) -> SweepResult:
    """Does the runs of ``trlb bench SETS -o OUTPUT`` (same arguments: ``planners`` a list or
    a comma-separated string, default the default planner; ``seeds`` ``"0..5"``, ``"0,3"`` or
    integers; ``instances`` per folder or spec; ``time_limit`` seconds per run; ``shard``
    ``"I/N"``) as Ray tasks, appending each record to OUTPUT as it arrives.

    ``address``: the Ray cluster to connect to (``"auto"``, ``"ray://host:10001"``); default
    a local cluster with ``num_cpus`` CPUs (default: all). When Ray is already initialised in
    this process, that connection is used and left open. ValueError for anything ``trlb
    bench`` refuses (exit 2), RayMissingError without Ray. ``quiet=False`` draws a progress
    bar on a terminal.
    """
    # Every argument is checked before Ray is needed: a bad spec is exit 2 with or without it.
    if resume and overwrite:
        raise ValueError("--resume and --overwrite exclude each other")
    if address is not None and num_cpus is not None:
        raise ValueError("--jobs sets the CPUs of a local cluster; with --address the cluster has its own")
    if num_cpus is not None and num_cpus < 1:
        raise ValueError("--jobs must be at least 1")
    time_limit = _check_time_limit(time_limit)
    output = os.fspath(output)
    seeds = seeds if isinstance(seeds, str) else ",".join(str(int(s)) for s in seeds)
    sets = [os.fspath(s) for s in sets]
    if not sets:
        raise ValueError("no sets given: the Ray runner needs sets to run (trlb bench -o OUTPUT summarises a file)")
    sweep = _trlb.Sweep(sets, _list(planners, "planners"), seeds, instances, None if shapes is None else os.fspath(shapes))
    for f, reason in sweep.skipped:
        _note(f"skipped {f}: {reason}")
    all_instances = sweep.instances
    _refuse_inputs(output, all_instances)

    contents = _trlb.read_bench_output(output, resume, overwrite)
    lines: List[str] = list(contents["lines"])
    plan = sweep.runs(shard, lines)  # the lines are those the file is cleaned to
    ray = _import_ray()
    if contents["needs_cleaning"]:
        if contents["torn_tail"] and not overwrite:
            _note(f"{output}: dropping an incomplete last line")
        if contents["duplicates"] and not overwrite:
            _note(f"{output}: dropping {contents['duplicates']} repeated run(s) (the first line of each is kept)")
        _rewrite(output, lines)
    if shard is not None:
        i, n = shard.split("/")
        _note(f"shard {i.strip()}/{n.strip()}: {plan['total'] - plan['elsewhere']} of {plan['total']} runs (the others belong to other shards)")
    if plan["already"]:
        _note(f"{plan['already']} runs already in {output}: skipped")
    if plan["repeated"]:
        _note(f"{plan['repeated']} runs repeat an instance given more than once (same content): done once")
    todo = plan["todo"]

    started_here = not ray.is_initialized()
    if started_here and todo:
        import logging  # noqa: PLC0415

        kw: Dict[str, Any] = {"include_dashboard": False, "logging_level": logging.WARNING}
        if address is None:
            kw["num_cpus"] = num_cpus
        ray.init(address=address, **kw)
    errors = 0
    out = _Appender(output)
    bar = _Progress(len(todo), quiet)
    try:
        if todo:
            errors = _stream(ray, all_instances, todo, time_limit, out, bar, lines)
    finally:
        bar.close()
        out.close()
        if started_here and ray.is_initialized():
            ray.shutdown()
    return SweepResult(
        records=[json.loads(line) for line in lines],
        summary=_trlb.bench_summary(lines),
        internal_errors=errors,
        new_runs=len(todo),
    )


def _stream(ray, instances, todo, time_limit, out, bar, lines) -> int:
    """Submits the runs (a bounded number in flight), writes each record as it arrives;
    returns the number of internal errors."""
    # Ray's default retries redo a run whose worker or node died: runs are deterministic, and
    # only the driver writes, so a retried run is still recorded once.
    remote = ray.remote(num_cpus=1)(_run_one)
    refs: Dict[int, Any] = {}
    cpus = int(ray.cluster_resources().get("CPU", 1))
    window = max(64, 8 * cpus)
    pending: List[Any] = []
    errors = 0
    nxt = 0
    while nxt < len(todo) or pending:
        while nxt < len(todo) and len(pending) < window:
            i, planner, seed = todo[nxt]
            if i not in refs:
                refs[i] = ray.put(instances[i])
            pending.append(remote.remote(instances[i].hash, [refs[i]], planner, seed, time_limit))
            nxt += 1
        ready, pending = ray.wait(pending, num_returns=1)
        if pending:
            more, pending = ray.wait(pending, num_returns=len(pending), timeout=0)
            ready += more
        for line in ray.get(ready):
            out.write(line)
            lines.append(line)
            r = json.loads(line)
            if r["status"] == "error":
                errors += 1
                _note(f"internal error on {r['instance']}: {r.get('error') or ''}")
            bar.step(f"{r['planner']} {r['status']} {r['instance']}")
    return errors


def main(argv: Optional[Sequence[str]] = None) -> int:
    """``python -m trlb.sweep``: the command line of :func:`run`; exit codes as ``trlb``
    (0 ok, 2 bad input, 3 internal errors in runs, Ray missing, or Ray failing)."""
    p = argparse.ArgumentParser(
        prog="python -m trlb.sweep",
        description="The runs of `trlb bench`, each a Ray task; writes trlb bench's JSON lines and prints its summary.",
    )
    p.add_argument("sets", nargs="+", help="instance sets as trlb bench takes them (folders, files, generator specs)")
    p.add_argument("-o", "--output", required=True, help="JSON-lines file the runs are appended to")
    p.add_argument("--planners", default=_trlb.DEFAULT_PLANNER, help="planners, comma separated (paper notation)")
    p.add_argument("--seeds", default="0", help="planner seeds: 0,1,2 or 0..3 (end excluded)")
    p.add_argument("--instances", type=int, default=None, help="instances per folder / per generator spec (default: all / 10)")
    p.add_argument("--time-limit", type=float, default=10.0, help="per-run wall-clock limit, seconds")
    p.add_argument("--shard", default=None, metavar="I/N", help="only the runs of share I of N (as trlb bench --shard)")
    p.add_argument("--shapes", default=None, help="folder of heteTORO named shapes")
    p.add_argument("--resume", action="store_true", help="keep the runs already in OUTPUT, do the missing ones")
    p.add_argument("--overwrite", action="store_true", help="start OUTPUT afresh")
    p.add_argument("--address", default=None, help="Ray cluster address (default: start a local cluster)")
    p.add_argument("--jobs", type=int, default=None, help="CPUs of the local cluster (default: all)")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    a = p.parse_args(argv)
    try:
        res = run(
            a.sets,
            a.output,
            planners=a.planners,
            seeds=a.seeds,
            instances=a.instances,
            time_limit=a.time_limit,
            shapes=a.shapes,
            resume=a.resume,
            overwrite=a.overwrite,
            shard=a.shard,
            address=a.address,
            num_cpus=a.jobs,
            quiet=a.quiet,
        )
    except RayMissingError as e:
        _note(str(e))
        return 3
    except ValueError as e:
        _note(str(e))
        return 2
    except Exception as e:  # Ray failures (a lost cluster, a task that could not run)
        _note(f"the sweep stopped: {type(e).__name__}: {e} (the runs recorded so far are kept: --resume continues)")
        return 3
    sys.stdout.write(res.summary)
    sys.stdout.flush()
    if res.internal_errors:
        _note(f'{res.internal_errors} runs hit an internal error (recorded with status "error")')
        return 3
    return 0


if __name__ == "__main__":
    # Through the package's module (not this __main__ copy), so Ray workers import the task
    # function by name.
    from trlb.sweep import main as _main

    sys.exit(_main())
