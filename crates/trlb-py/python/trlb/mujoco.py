"""Execute a plan in MuJoCo: gravity, contacts, a mocap-driven gripper that welds the object it
grasps. Needs the optional extra: ``pip install './crates/trlb-py[mujoco]'``.

The scene is ``trlb.mjcf(instance, unit_m)`` and the motion ``trlb.trajectory(instance, plan,
unit_m)`` (the files ``trlb export`` writes): the gripper's mocap body follows the waypoints
(positions linearly, orientations by slerp, at the trajectory's times); reaching the pick's
``descend`` waypoint activates the object's weld (holding it where it is, as a suction cup
would), reaching the place's ``descend`` waypoint deactivates it. The report says, per action
and overall:

- the final pose error of the moved object against where the action puts it, and of every
  object against its goal at the end (position in metres, angle in degrees; a disc's turn
  about z is irrelevant, its tilt counts);
- the largest displacement of an object not being moved during the action;
- every contact between the carried object and another object deeper than
  ``contact_tol_m`` (the planner allows touching; the solver's contacts between touching
  objects are a few micrometres deep).

>>> import trlb, trlb.mujoco                                  # doctest: +SKIP
>>> inst = trlb.generate("discs:n=6:density=0.3:seed=1")      # doctest: +SKIP
>>> report = trlb.mujoco.execute(inst, trlb.solve(inst), table_m=0.6)  # doctest: +SKIP
>>> report["ok"]                                              # doctest: +SKIP
True

``python -m trlb.mujoco INSTANCE PLAN`` prints the report and exits 1 when a check fails.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from pathlib import Path
from typing import Any, Dict, List, Optional

import numpy as np

from . import _trlb

try:  # The extra is optional: the rest of the package works without it.
    import mujoco as _mj
except ImportError as _e:  # pragma: no cover - exercised only without the extra
    _mj = None
    _IMPORT_ERROR: Optional[BaseException] = _e
else:
    _IMPORT_ERROR = None

#: Default checks (the issue's): final errors at most 2 mm and 1 degree, no object not being
#: moved displaced by more than 1 mm, no carried-object contact deeper than 0.1 mm.
POSITION_TOL_M = 0.002
ANGLE_TOL_DEG = 1.0
DISPLACEMENT_TOL_M = 0.001
CONTACT_TOL_M = 0.0001
#: Simulated seconds of rest before the first action and after the last.
SETTLE_S = 0.3

#: Where each action's motion switches the weld: index of its waypoints (approach 0,
#: descend 1, grasp 2, lift 3, transfer 4, descend 5, release 6, retreat 7).
_GRASP_AT, _RELEASE_AT = 1, 5


def _require() -> Any:
    if _mj is None:
        raise ImportError(
            f"trlb.mujoco needs MuJoCo ({_IMPORT_ERROR}): pip install './crates/trlb-py[mujoco]' "
            "(or pip install mujoco)"
        )
    return _mj


def _wxyz(q) -> np.ndarray:
    """MuJoCo's w, x, y, z order of a trajectory's [x, y, z, w] quaternion."""
    return np.array([q[3], q[0], q[1], q[2]], dtype=float)


def _slerp(a: np.ndarray, b: np.ndarray, s: float) -> np.ndarray:
    d = float(np.dot(a, b))
    if d < 0.0:
        b, d = -b, -d
    if d > 0.9995:
        q = a + s * (b - a)
        return q / np.linalg.norm(q)
    th = math.acos(d)
    return (math.sin((1 - s) * th) * a + math.sin(s * th) * b) / math.sin(th)


def _yaw_quat(theta: float) -> np.ndarray:
    return np.array([math.cos(theta / 2), 0.0, 0.0, math.sin(theta / 2)])


def _angle_deg(q: np.ndarray, target: np.ndarray, disc: bool) -> float:
    """Rotation from `target` to `q` in degrees; for a disc only its tilt (its turn about z is
    irrelevant)."""
    if disc:
        # The body's z axis against the world's: the tilt.
        w, x, y, z = q
        zz = 1.0 - 2.0 * (x * x + y * y)
        return math.degrees(math.acos(max(-1.0, min(1.0, zz))))
    d = abs(float(np.dot(q, target)))
    return math.degrees(2.0 * math.acos(max(-1.0, min(1.0, d))))


def _table_unit(instance, unit_m: Optional[float], table_m: Optional[float]) -> float:
    if table_m is not None:
        if not (isinstance(table_m, (int, float)) and math.isfinite(table_m) and table_m > 0):
            raise ValueError(f"table_m {table_m!r} must be a positive number of metres")
        return float(table_m) / max(instance.workspace)
    return 1.0 if unit_m is None else float(unit_m)


def execute(
    instance,
    plan,
    frames: Optional[os.PathLike] = None,
    *,
    unit_m: Optional[float] = None,
    table_m: Optional[float] = None,
    speed_m_s: Optional[float] = None,
    position_tol_m: float = POSITION_TOL_M,
    angle_tol_deg: float = ANGLE_TOL_DEG,
    displacement_tol_m: float = DISPLACEMENT_TOL_M,
    contact_tol_m: float = CONTACT_TOL_M,
    fps: float = 12.0,
    size: tuple = (320, 240),
    camera: str = "overview",
    check: bool = True,
) -> Dict[str, Any]:
    """Runs `plan` (anything ``trlb.check`` takes) on `instance` in MuJoCo and returns the
    report (a dict, see the module's documentation): ``ok``, ``failures`` (one line per
    failed check), ``actions`` (per action: ``object``, ``kind``, ``error_m``, ``error_deg``,
    ``displacement_m``, ``displaced`` (the id), ``contacts``), ``objects`` (per object its
    final ``error_m`` and ``error_deg`` against its goal), the maxima, ``steps``,
    ``sim_time_s`` and ``wall_time_s``.

    Lengths are scaled by `unit_m` metres per instance unit (default 1), or so that the
    workspace's longer side is `table_m` metres. `speed_m_s` replaces the robot model's speed
    (metres per second); the pick and place times are the robot model's. An instance without a
    unit takes the scale as its unit, so its default speed is 0.5 m/s. With `frames` (a
    folder) it writes PNG frames of the camera `camera` at `fps` frames per simulated second
    and ``run.gif`` (see `gif`). Raises ValueError for bad input and ``trlb.InvalidPlanError``
    for a plan the validator rejects; ``check=False`` runs such a plan anyway (to see what the
    simulation catches).
    """
    mj = _require()
    unit = _table_unit(instance, unit_m, table_m)
    if instance.unit is None:
        # The scale chosen is the instance's unit: the default speed (0.5 m/s) follows it.
        instance = instance.with_unit(unit)
    if speed_m_s is not None:
        if not (math.isfinite(speed_m_s) and speed_m_s > 0):
            raise ValueError(f"speed_m_s {speed_m_s!r} must be a positive number of metres per second")
        instance = instance.with_robot({"speed": speed_m_s / unit})
    traj = json.loads(_trlb.trajectory(instance, plan, unit, check=check))
    model = mj.MjModel.from_xml_string(_trlb.mjcf(instance, unit))
    data = mj.MjData(model)
    started = time.perf_counter()

    ids = list(instance.ids)
    index = {i: k for k, i in enumerate(ids)}
    shapes = instance.shapes
    disc = [s["kind"] == "disc" for s in shapes]
    body = np.array([model.body(f"object_{i}").id for i in ids])
    weld = [model.equality(f"grasp_{i}").id for i in ids]
    gripper = model.body("gripper").id
    mocap = int(model.body_mocapid[gripper])
    # Object index of each body (-1: the world, the table, the gripper, goal shadows).
    object_of_body = np.full(model.nbody, -1)
    object_of_body[body] = np.arange(len(ids))
    object_of_geom = object_of_body[model.geom_bodyid]
    top = traj["table_top_m"]

    # Waypoints in time order, each with the weld event it triggers.
    points: List[tuple] = [(traj["start"]["t"], traj["start"], None)]
    for k, a in enumerate(traj["actions"]):
        for j, w in enumerate(a["waypoints"]):
            event = ("grasp", k) if j == _GRASP_AT else ("release", k) if j == _RELEASE_AT else None
            if j == 7:
                event = ("done", k)
            points.append((w["t"], w, event))
    points.append((traj["end"]["t"], traj["end"], ("end", None)))
    pos = [np.array(p[1]["position"], dtype=float) for p in points]
    quat = [_wxyz(p[1]["orientation"]) for p in points]

    renderer = None
    frame_paths: List[Path] = []
    if frames is not None:
        out = Path(frames)
        out.mkdir(parents=True, exist_ok=True)
        renderer = mj.Renderer(model, height=int(size[1]), width=int(size[0]))

    def render(t: float) -> None:
        renderer.update_scene(data, camera=camera)
        from PIL import Image

        p = Path(frames) / f"frame-{len(frame_paths):05d}.png"
        Image.fromarray(renderer.render()).save(p)
        frame_paths.append(p)

    def poses() -> tuple:
        return data.xpos[body].copy(), data.xquat[body].copy()

    def set_mocap(p, q) -> None:
        data.mocap_pos[mocap] = p
        data.mocap_quat[mocap] = q

    # The objects settle on the table with the gripper at home.
    set_mocap(pos[0], quat[0])
    mj.mj_forward(model, data)
    dt = model.opt.timestep
    steps = 0
    next_frame = 0.0
    while data.time < SETTLE_S:
        mj.mj_step(model, data)
        steps += 1
    t0 = data.time

    actions: List[Dict[str, Any]] = []
    carried = -1
    contacts: List[Dict[str, Any]] = []
    action_start = poses()
    nxt = 1  # the next waypoint to reach
    end_t = points[-1][0]
    while True:
        t = data.time - t0
        # Events of every waypoint reached (several when durations are zero).
        while nxt < len(points) and points[nxt][0] <= t + 1e-12:
            event = points[nxt][2]
            if event is not None:
                what, k = event
                if what == "grasp":
                    i = index[traj["actions"][k]["object"]]
                    e = weld[i]
                    # Hold the object where it is, in the gripper's frame (body2 in body1).
                    gp, gq = data.xpos[gripper], data.xquat[gripper]
                    inv = np.zeros(4)
                    mj.mju_negQuat(inv, gq)
                    rel = np.zeros(3)
                    mj.mju_rotVecQuat(rel, data.xpos[body[i]] - gp, inv)
                    rq = np.zeros(4)
                    mj.mju_mulQuat(rq, inv, data.xquat[body[i]])
                    model.eq_data[e][3:6] = rel
                    model.eq_data[e][6:10] = rq
                    data.eq_active[e] = 1
                    carried = i
                elif what == "release":
                    data.eq_active[weld[index[traj["actions"][k]["object"]]]] = 0
                    carried = -1
                elif what == "done":
                    actions.append(_action_report(traj, k, index, disc, body, data, action_start, contacts, top))
                    contacts = []
                    action_start = poses()
            nxt += 1
        if nxt >= len(points) and t >= end_t + SETTLE_S:
            break
        if nxt >= len(points):
            set_mocap(pos[-1], quat[-1])
        else:
            ta, tb = points[nxt - 1][0], points[nxt][0]
            s = 1.0 if tb <= ta else min(1.0, max(0.0, (t + dt - ta) / (tb - ta)))
            set_mocap(pos[nxt - 1] + s * (pos[nxt] - pos[nxt - 1]), _slerp(quat[nxt - 1], quat[nxt], s))
        mj.mj_step(model, data)
        steps += 1
        if carried >= 0 and data.ncon:
            n = data.ncon
            g1 = object_of_geom[data.contact.geom1[:n]]
            g2 = object_of_geom[data.contact.geom2[:n]]
            depth = -data.contact.dist[:n]
            hit = ((g1 == carried) & (g2 >= 0) | (g2 == carried) & (g1 >= 0)) & (depth > contact_tol_m)
            for c in np.nonzero(hit)[0]:
                other = int(g2[c] if g1[c] == carried else g1[c])
                contacts.append({"object": ids[other], "depth_m": float(depth[c]), "t": float(t)})
        if renderer is not None and data.time - t0 >= next_frame:
            render(t)
            next_frame += 1.0 / fps

    final_p, final_q = poses()
    goal = instance.goal
    objects = []
    for i, oid in enumerate(ids):
        target = np.array([goal[i][0] * unit, goal[i][1] * unit, top])
        objects.append(
            {
                "object": oid,
                "error_m": float(np.linalg.norm(final_p[i] - target)),
                "error_deg": _angle_deg(final_q[i], _yaw_quat(goal[i][2]), disc[i]),
            }
        )
    report = _summary(actions, objects, position_tol_m, angle_tol_deg, displacement_tol_m)
    report.update(
        unit_m=unit,
        steps=steps,
        sim_time_s=float(data.time),
        wall_time_s=time.perf_counter() - started,
        execution_time_s=traj["execution_time_s"],
    )
    if renderer is not None:
        renderer.close()
        if frame_paths:
            gif(frame_paths, Path(frames) / "run.gif", fps=fps)
        report["frames"] = [str(p) for p in frame_paths]
    return report


def _action_report(traj, k, index, disc, body, data, start, contacts, top) -> Dict[str, Any]:
    a = traj["actions"][k]
    i = index[a["object"]]
    p, q = data.xpos[body].copy(), data.xquat[body].copy()
    x, y, theta = a["to"]
    moved = np.linalg.norm(p - start[0], axis=1)
    moved[i] = 0.0
    j = int(np.argmax(moved))
    ids = list(index)
    return {
        "object": a["object"],
        "kind": a["kind"],
        "error_m": float(np.linalg.norm(p[i] - np.array([x, y, top]))),
        "error_deg": _angle_deg(q[i], _yaw_quat(theta), disc[i]),
        "displacement_m": float(moved[j]),
        "displaced": ids[j] if moved[j] > 0 else None,
        "contacts": contacts,
    }


def _summary(actions, objects, position_tol_m, angle_tol_deg, displacement_tol_m) -> Dict[str, Any]:
    failures = []
    for k, a in enumerate(actions):
        if a["error_m"] > position_tol_m or a["error_deg"] > angle_tol_deg:
            failures.append(
                f"action {k} (object {a['object']}): placed {a['error_m'] * 1000:.3f} mm, "
                f"{a['error_deg']:.3f} deg from its pose"
            )
        if a["displacement_m"] > displacement_tol_m:
            failures.append(
                f"action {k} (object {a['object']}): object {a['displaced']} not being moved "
                f"was displaced by {a['displacement_m'] * 1000:.3f} mm"
            )
        if a["contacts"]:
            deepest = max(a["contacts"], key=lambda c: c["depth_m"])
            others = sorted({c["object"] for c in a["contacts"]})
            failures.append(
                f"action {k} (object {a['object']}): the carried object touched objects {others} "
                f"(deepest {deepest['depth_m'] * 1000:.3f} mm at t = {deepest['t']:.2f} s)"
            )
    for o in objects:
        if o["error_m"] > position_tol_m or o["error_deg"] > angle_tol_deg:
            failures.append(
                f"object {o['object']}: ends {o['error_m'] * 1000:.3f} mm, {o['error_deg']:.3f} deg from its goal"
            )
    return {
        "ok": not failures,
        "failures": failures,
        "actions": actions,
        "objects": objects,
        "max_error_m": max((o["error_m"] for o in objects), default=0.0),
        "max_error_deg": max((o["error_deg"] for o in objects), default=0.0),
        "max_displacement_m": max((a["displacement_m"] for a in actions), default=0.0),
        "contacts": sum(len(a["contacts"]) for a in actions),
    }


def gif(frames, out: os.PathLike, fps: float = 12.0) -> Path:
    """Writes the PNG `frames` (paths, in order) as an animated GIF `out` (Pillow), looping."""
    from PIL import Image

    images = [Image.open(p).convert("P", palette=Image.Palette.ADAPTIVE, colors=128) for p in frames]
    if not images:
        raise ValueError("gif: no frames")
    out = Path(out)
    images[0].save(out, save_all=True, append_images=images[1:], duration=int(1000 / fps), loop=0, optimize=True)
    return out


def format_report(report: Dict[str, Any]) -> str:
    """The report as the lines ``python -m trlb.mujoco`` prints."""
    lines = []
    for k, a in enumerate(report["actions"]):
        lines.append(
            f"action {k}: object {a['object']} to {a['kind']}: error {a['error_m'] * 1000:.3f} mm "
            f"{a['error_deg']:.3f} deg, others moved <= {a['displacement_m'] * 1000:.3f} mm, "
            f"{len(a['contacts'])} contacts"
        )
    lines.append(
        f"{len(report['actions'])} actions in {report['sim_time_s']:.1f} simulated s "
        f"({report['wall_time_s']:.2f} s wall): worst final error {report['max_error_m'] * 1000:.3f} mm, "
        f"{report['max_error_deg']:.3f} deg; largest displacement {report['max_displacement_m'] * 1000:.3f} mm; "
        f"{report['contacts']} carried-object contacts"
    )
    lines += [f"FAILED: {f}" for f in report["failures"]]
    lines.append("ok: every check passed" if report["ok"] else f"failed: {len(report['failures'])} checks")
    return "\n".join(lines)


def main(argv: Optional[List[str]] = None) -> int:
    """``python -m trlb.mujoco INSTANCE PLAN``: exit 0 when every check passes, 1 when one
    fails, 2 for bad input."""
    p = argparse.ArgumentParser(prog="python -m trlb.mujoco", description=__doc__.split("\n\n")[0])
    p.add_argument("instance", help="instance file (trlb-instance/1, heteTORO, or START.json+GOAL.json)")
    p.add_argument("plan", help="plan file (trlb-plan/1)")
    scale = p.add_mutually_exclusive_group()
    scale.add_argument("--unit-m", type=float, default=None, help="metres per instance unit (default 1)")
    scale.add_argument("--table-m", type=float, default=None, help="scale so that the workspace's longer side is this many metres")
    p.add_argument("--speed-m-s", type=float, default=None, help="gripper speed, metres per second (default: the robot model's)")
    p.add_argument("--frames", default=None, help="folder for PNG frames and run.gif")
    p.add_argument("--position-tol-m", type=float, default=POSITION_TOL_M, help="largest final position error (default 0.002)")
    p.add_argument("--angle-tol-deg", type=float, default=ANGLE_TOL_DEG, help="largest final angle error (default 1)")
    p.add_argument("--displacement-tol-m", type=float, default=DISPLACEMENT_TOL_M, help="largest displacement of an object not being moved (default 0.001)")
    p.add_argument("--json", action="store_true", help="print the report as JSON")
    args = p.parse_args(argv)
    try:
        inst = _trlb.Instance.from_file(args.instance)
        plan = Path(args.plan).read_text()
        report = execute(
            inst,
            plan,
            args.frames,
            unit_m=args.unit_m,
            table_m=args.table_m,
            speed_m_s=args.speed_m_s,
            position_tol_m=args.position_tol_m,
            angle_tol_deg=args.angle_tol_deg,
            displacement_tol_m=args.displacement_tol_m,
        )
    except (ValueError, OSError) as e:
        print(f"trlb.mujoco: {e}", file=sys.stderr)
        return 1 if isinstance(e, _trlb.InvalidPlanError) else 2
    print(json.dumps(report, indent=1) if args.json else format_report(report))
    return 0 if report["ok"] else 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
