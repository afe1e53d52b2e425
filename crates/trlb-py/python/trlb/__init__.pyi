"""Type stubs of the trlb package (the compiled module trlb._trlb)."""

import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
DEFAULT_PLANNER: str
"""The planner used when none is named (paper notation with our extensions: ``RBM-SP-BST+near+repair+fallback``)."""

ShapeLike = Union[float, Mapping[str, Any]]
"""A disc radius, or a dict of the instance format: ``{"kind": "disc", "radius": r}``,
``{"kind": "rectangle" | "ellipse", "length": l, "width": w}``,
``{"kind": "polygon", "points": [[x, y], ...]}``."""

Action = Tuple[int, float, float, float, str]
"""``(object id, x, y, theta, kind)``, kind ``"goal"``, ``"buffer"`` or ``"handover"`` (a
direct transfer between two arms: the object held at the pose, taken over by the next
action)."""

PlanLike = Union["SolveResult", str, Sequence[Sequence[Any]], npt.ArrayLike]
"""A SolveResult, a ``trlb-plan/1`` JSON text, a sequence of ``(object id, x, y, theta[, kind])``
or a ``(k, 5)`` array as ``SolveResult.actions_array``."""

PathLike = Union[str, "os.PathLike[str]"]

class InvalidPlanError(ValueError):
    """A plan that collides, leaves the workspace or does not reach the goal; the message
    names the first bad action and object."""

class Instance:
    """A validated instance: a workspace and objects with a start and a goal pose each."""

    @staticmethod
    def from_json(text: str) -> "Instance":
        """Reads a ``trlb-instance/1`` JSON text; ValueError names the object and reason."""
    @staticmethod
    def from_file(
        path: PathLike,
        goal: Optional[PathLike] = None,
        *,
        shapes: Optional[PathLike] = None,
        unit: Optional[Union[str, float]] = None,
    ) -> "Instance":
        """Loads a ``trlb-instance/1`` file, a heteTORO file (named shapes from ``shapes``,
        default ``<root>/shapes``), or a TRLB pair: ``"START.json+GOAL.json"`` or
        ``from_file(start, goal)``; ``unit`` (``"m"``, ``"cm"``, ``"mm"``, ``"in"`` or metres
        per unit) over the file's."""
    @staticmethod
    def from_arrays(
        workspace: Union[Tuple[float, float], Mapping[str, float]],
        shapes: Union[ShapeLike, Sequence[ShapeLike]],
        start: npt.ArrayLike,
        goal: npt.ArrayLike,
        *,
        ids: Optional[Sequence[int]] = None,
        name: Optional[str] = None,
        weights: Optional[npt.ArrayLike] = None,
        robot: Optional[Mapping[str, Any]] = None,
        unit: Optional[Union[str, float]] = None,
        heights: Optional[Sequence[Optional[float]]] = None,
    ) -> "Instance":
        """Builds an instance from ``(n, 3)`` pose arrays ``[x, y, theta]`` (radians), one
        shape for all objects or one per object, and ``(width, height)``; ``weights``: n
        positive numbers (the ``weighted`` objective's cost per action, default 1);
        ``robot``: a dict with any of ``home`` ``(x, y)``, ``speed`` (unit per second),
        ``pick_time``, ``place_time``, ``handover_time`` (a direct transfer between two arms,
        seconds), ``base`` ``[x, y]``, ``reach`` (``"table"``,
        ``{"min": r, "max": R}`` or ``{"polygon": [[x, y], ...]}``), ``gripper``
        (``{"kind": "suction"}`` or ``{"kind": "parallel", "opening": w}``), ``arms`` (a list of
        ``{"base": [x, y], "home": ..., "reach": ..., "speed": ..., "pick_time": ...,
        "place_time": ...}``, instead of ``base`` and ``reach``) and ``arm_separation``; ``unit``: ``"m"``,
        ``"cm"``, ``"mm"``, ``"in"`` or metres per unit (default None: no execution time from
        the default speed); ``heights``: n heights or ``None`` (the default). Bad values
        raise ValueError naming the object or the field; so does a start or goal out of
        reach, or an object too wide for the gripper."""
    def with_robot(self, robot: Mapping[str, Any]) -> "Instance":
        """A copy with the given robot fields replaced (ValueError naming a bad field)."""
    @property
    def heights(self) -> List[float]:
        """Per-object heights (given or default), in object order."""
    def to_json(self) -> str:
        """The instance as ``trlb-instance/1`` JSON (reads back to the same instance)."""
    @property
    def name(self) -> Optional[str]: ...
    @property
    def workspace(self) -> Tuple[float, float]:
        """``(width, height)``."""
    @property
    def ids(self) -> List[int]: ...
    @property
    def shapes(self) -> List[Dict[str, Any]]:
        """Shapes as dicts of the file format."""
    @property
    def start(self) -> npt.NDArray[np.float64]:
        """``(n, 3)`` start poses (a copy)."""
    @property
    def goal(self) -> npt.NDArray[np.float64]:
        """``(n, 3)`` goal poses (a copy)."""
    @property
    def weights(self) -> List[float]:
        """Per-object weights, in object order."""
    @property
    def robot(self) -> Dict[str, Any]:
        """The robot model: ``home`` ``(x, y)``, ``speed``, ``pick_time``, ``place_time``,
        ``handover_time``, ``table_top``, ``clearance``, ``base``, ``reach``, ``gripper`` and ``arm_separation`` as
        in the file format; with several arms ``arms`` instead of ``base`` and ``reach``."""
    @property
    def unit(self) -> Optional[Union[str, float]]:
        """The length unit (``"mm"``, ..., or metres per unit), None when not known."""
    def with_unit(self, unit: Optional[Union[str, float]]) -> "Instance":
        """This instance in ``unit``; the robot's default speed (0.5 m/s) follows it."""
    @property
    def density(self) -> float:
        """Total footprint area over workspace area."""
    def __len__(self) -> int: ...
    def _repr_svg_(self) -> str: ...

class SolveResult:
    """The outcome of ``solve``: a status and, when solved, a validated plan."""

    @property
    def status(self) -> str:
        """``solved``, ``time_limit``, ``expansion_limit``, ``node_limit``, ``check_limit``,
        ``state_limit``, ``cancelled``, ``attempts_exhausted`` or ``no_plan_at_resolution``."""
    @property
    def solved(self) -> bool: ...
    @property
    def message(self) -> str:
        """The status in a sentence."""
    @property
    def actions(self) -> List[Action]:
        """``(object id, x, y, theta, kind)`` tuples; empty when not solved."""
    @property
    def actions_array(self) -> npt.NDArray[np.float64]:
        """``(k, 5)``: object id, x, y, theta, 1.0 for a buffer placement (0.0 for goal, 2.0 for
        a direct transfer)."""
    @property
    def stats(self) -> Dict[str, Any]:
        """planner, seed, time_s, actions, buffers, collision_checks, lower_bound,
        lower_bound_exact, running_buffer, tree_nodes, expansions, components,
        components_exact, peak_rss_bytes (peak
        resident set size of the whole process when the run ended, int or None; not written
        to plan files)."""
    @property
    def schedule(self) -> Optional[List[Dict[str, Any]]]:
        """None without a schedule (one arm, or no plan); else per action, aligned with
        ``actions``: ``{"arm": int, "start": float, "end": float, "handoff": bool, "retreat": bool}``."""
    @property
    def makespan(self) -> Optional[float]:
        """Seconds until the last arm is back home under the schedule; None without one."""
    @property
    def instance(self) -> Instance: ...
    def to_json(self) -> str:
        """The plan as ``trlb-plan/1`` JSON; ValueError when there is no plan."""
    def __len__(self) -> int: ...
    def _repr_svg_(self) -> str: ...

def solve(
    instance: Instance, planner: str = ..., seed: int = 0, time_limit: float = 10.0, first_plan: bool = False
) -> SolveResult:
    """Plans (GIL released). ``planner``: ``auto`` (``DEFAULT_PLANNER``, the anytime planner)
    or paper notation; ``time_limit`` in seconds; ``first_plan`` stops ``auto`` at its first
    plan. A limit reached is a status, not an exception."""

def trajectory(instance: Instance, plan: PlanLike, unit_m: float = 1.0, *, check: bool = True) -> str:
    """The plan's gripper waypoints as ``trlb-trajectory/1`` JSON text, in metres; ValueError
    when the instance has neither a unit nor a robot speed (no time to give)."""
def mjcf(instance: Instance, unit_m: float = 1.0) -> str:
    """The instance's MuJoCo scene (MJCF text), in metres."""
def check(instance: Instance, plan: PlanLike) -> Dict[str, Any]:
    """Replays the plan; returns actions, buffers, running_buffer, moved_more_than_once, or
    raises InvalidPlanError naming the first bad action and object."""

def inspect(instance: Instance, time_limit: float = 2.0) -> Dict[str, Any]:
    """objects, moving, edges, components, scc_sizes, monotone, lower_bound,
    lower_bound_exact, density, unit, metres_per_unit, collision_checks (as ``trlb inspect --json``)."""

def generate(
    spec: Optional[str] = None,
    *,
    family: str = ...,
    n: int = ...,
    density: float = ...,
    seed: int = ...,
    sizes: str = ...,
    aspect: Union[float, str] = ...,
    shapes: Union[str, Sequence[str]] = ...,
    gap: float = ...,
    width: float = ...,
    height: float = ...,
) -> Instance:
    """A seeded random instance from a spec string (``"discs:n=20:density=0.5:seed=3"``) or
    keywords (``family="discs", n=20, density=0.5, seed=3``)."""

def render_svg(
    instance: Instance,
    plan: Optional[PlanLike] = None,
    step: Optional[int] = None,
    *,
    width: Optional[int] = None,
    arrows: bool = False,
) -> str:
    """SVG: the instance, the arrangement after ``step`` actions of ``plan``, or a grid of
    the plan's steps."""
