"""craneplan: minimum-time, certified trajectory planning for overhead cranes.

The planner is craneplan's Rust core; this package gives it Python objects. Every report
is the command line's JSON (``craneplan plan --format json`` and so on), read into a dict,
so ``to_dict()`` equals what the command line writes, number for number.

>>> import craneplan
>>> problem = craneplan.Problem.from_toml("examples/paper-simulation.toml")
>>> plan = craneplan.plan(problem)
>>> plan.status, plan.arrival_time
('optimal', 7.68)

Units are SI throughout and angles are in radians. Bad input raises
:class:`ProblemError` (a ``ValueError``) with the command line's message; a problem without
a plan is a :class:`Plan` whose ``status`` says so. Planning releases the interpreter, so a
thread pool plans several moves at once.
"""

from __future__ import annotations

import copy
import json
import os
from typing import Any, Dict, Mapping, Optional, Union

import numpy as np

from . import _native
from ._native import ProblemError, __version__

__all__ = [
    "Problem",
    "ProblemError",
    "Plan",
    "Comparison",
    "Evaluation",
    "Simulation",
    "plan",
    "compare",
    "evaluate",
    "simulate",
    "__version__",
]

PathLike = Union[str, "os.PathLike[str]"]


def _plain(value: Any) -> Any:
    """A numpy scalar or array as the Python number or list json can write."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"{type(value).__name__} is not a number, a string, a list or a dict")


class Problem:
    """A validated planning problem: the tables and keys of a problem file.

    Make one with :meth:`from_toml` or :meth:`from_dict`; :meth:`to_dict` gives its tables
    back, with every default filled in. A file (or dict) with values written ``[x, y]`` is a
    two-axis problem: :func:`plan`, :func:`compare` and :func:`evaluate` answer it (as
    ``craneplan plan``, ``compare`` and ``evaluate`` do), :func:`simulate` runs its plan open
    loop on the spherical pendulum (as ``craneplan simulate`` does; other controllers raise
    :class:`ProblemError`), and ``to_dict`` writes each axis's values ``[x, y]``.
    """

    __slots__ = ("_native",)

    def __init__(self, native: "_native.Problem") -> None:
        self._native = native

    @classmethod
    def from_toml(cls, path: PathLike) -> "Problem":
        """Reads and validates the problem file (TOML) at ``path``."""
        return cls(_native.Problem.from_toml(os.fspath(path)))

    @classmethod
    def from_dict(cls, tables: Mapping[str, Any]) -> "Problem":
        """Reads and validates a problem given as nested dicts: the file's tables and keys,
        e.g. ``{"crane": {"rope_length": 1.2}, "target": {"position": 10.0}, ...}``
        (``hoist`` is a list of dicts); values written ``[x, y]`` make a two-axis problem, as in
        a file. Numbers may be numpy scalars."""
        try:
            text = json.dumps(tables, default=_plain, allow_nan=True)
        except (TypeError, ValueError) as e:
            raise ProblemError(f"problem: {e}") from None
        return cls(_native.Problem.from_json(text))

    def to_dict(self) -> Dict[str, Any]:
        """The problem's tables and keys as nested dicts, defaults included;
        ``Problem.from_dict(p.to_dict())`` plans the same move."""
        return json.loads(self._native.to_json())

    def __repr__(self) -> str:
        return repr(self._native)


class _Report:
    """A report of the command line, read from its JSON."""

    __slots__ = ("_doc",)

    def __init__(self, text: str) -> None:
        self._doc: Dict[str, Any] = json.loads(text)

    def to_dict(self) -> Dict[str, Any]:
        """The report as the command line writes it with ``--format json``."""
        return copy.deepcopy(self._doc)

    def __getitem__(self, key: str) -> Any:
        return self._doc[key]

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self._summary()})"

    def _summary(self) -> str:
        return ", ".join(f"{k}={self._doc.get(k)!r}" for k in ("status", "arrival_time"))


def _arrays(columns: Optional[Mapping[str, Any]]) -> Dict[str, np.ndarray]:
    """Columns of a trajectory as numpy float64 arrays, keyed like the JSON's."""
    if not columns:
        return {}
    return {name: np.asarray(values, dtype=np.float64) for name, values in columns.items()}


class Plan(_Report):
    """The answer to a planning problem (``craneplan plan --format json``)."""

    __slots__ = ()

    @property
    def status(self) -> str:
        """``"optimal"``, ``"infeasible"`` (no plan within ``planner.max_duration``) or
        ``"solver_failure"``."""
        return self._doc["status"]

    @property
    def arrival_time(self) -> Optional[float]:
        """The minimum time (s), ``samples * sample_period``; ``None`` without a plan."""
        return self._doc.get("arrival_time")

    @property
    def samples(self) -> Optional[int]:
        """The least number of samples N*; ``None`` without a plan."""
        return self._doc.get("samples")

    @property
    def sample_period(self) -> float:
        """The sample period T (s)."""
        return self._doc["sample_period"]

    @property
    def certificate(self) -> Optional[Dict[str, Any]]:
        """The proof that N* - 1 samples cannot work (the Farkas check, under
        ``"infeasible"``), with the plan's slack in its limits; ``None`` without a plan."""
        return copy.deepcopy(self._doc.get("certificate"))

    @property
    def binding(self) -> list:
        """Which limits set the time, from the certificate at N* - 1: one dict per limit
        (``limit``, ``share``, ``first_time``, ``last_time``, ``peak_time``), largest
        share first; the shares sum to 1."""
        return copy.deepcopy(self._doc.get("binding", []))

    @property
    def sensitivity(self) -> Optional[Dict[str, Optional[float]]]:
        """With ``sensitivity=True``: the arrival time's change (s) with each limit 1 %
        looser."""
        return copy.deepcopy(self._doc.get("sensitivity"))

    @property
    def requirement(self) -> Optional[Dict[str, Any]]:
        """With a ``requirement`` table: whether the move arrives within its time, and when
        not, the shortfall, the binding limits and the sensitivities."""
        return copy.deepcopy(self._doc.get("requirement"))

    @property
    def message(self) -> Optional[str]:
        """Why there is no plan, when there is none."""
        return self._doc.get("message")

    @property
    def trajectory(self) -> Dict[str, np.ndarray]:
        """The sampled motion: ``t`` (s), ``x`` (m), ``v`` (m/s), ``theta`` (rad),
        ``omega`` (rad/s), ``a`` (m/s^2), and ``jerk``, ``theta2``, ``omega2``,
        ``rope_length``, ``rope_rate`` where the model has them; on two axes the second
        axis's too (``y``, ``v_y``, ``theta_y``, ``omega_y``, ``a_y``, ...); empty without a
        plan."""
        return _arrays(self._doc.get("trajectory"))


class Comparison(_Report):
    """Every method on one problem (``craneplan compare --format json``)."""

    __slots__ = ()

    @property
    def methods(self) -> list:
        """One dict per method: ``name``, ``arrival_time``, ``max_swing``, ... ."""
        return copy.deepcopy(self._doc["methods"])

    @property
    def notes(self) -> list:
        """What the comparison noticed, in words (none on two axes)."""
        return list(self._doc.get("notes", []))

    def _summary(self) -> str:
        return ", ".join(f"{m['name']}={m['arrival_time']!r}" for m in self._doc["methods"])


class Evaluation(_Report):
    """A recorded motion judged against the problem (``craneplan evaluate --format json``)."""

    __slots__ = ()

    @property
    def passed(self) -> bool:
        """Whether the recording arrives and keeps every limit."""
        return self._doc["passed"]

    @property
    def arrival_time(self) -> Optional[float]:
        """When the recording arrives (s); ``None`` when it never does."""
        return self._doc.get("arrival_time")

    def _summary(self) -> str:
        return f"passed={self.passed!r}, arrival_time={self.arrival_time!r}"


class Simulation(_Report):
    """The plan simulated on the nonlinear crane (``craneplan simulate --format json``)."""

    __slots__ = ()

    @property
    def status(self) -> str:
        """The plan's status; without a plan there is no simulation."""
        return self._doc["status"]

    @property
    def passed(self) -> Optional[bool]:
        """Whether the simulated crane arrives and keeps every limit."""
        return self._doc.get("passed")

    @property
    def trajectory(self) -> Dict[str, np.ndarray]:
        """The simulated motion, keyed like the JSON's columns; empty without a plan."""
        return _arrays(self._doc.get("trajectory"))


def _problem(problem: Union[Problem, PathLike, Mapping[str, Any]]) -> "_native.Problem":
    if isinstance(problem, Problem):
        return problem._native
    if isinstance(problem, Mapping):
        return Problem.from_dict(problem)._native
    if isinstance(problem, (str, os.PathLike)):
        return Problem.from_toml(problem)._native
    raise TypeError(
        f"problem must be a craneplan.Problem, a path or a dict, not {type(problem).__name__}"
    )


def plan(
    problem: Union[Problem, PathLike, Mapping[str, Any]],
    method: str = "fast",
    time_limit: Optional[float] = None,
    sensitivity: bool = False,
) -> Plan:
    """Plans the minimum-time move of ``problem`` (a :class:`Problem`, a path to a problem
    file or a dict of its tables). ``method`` is ``"fast"`` (structured interior point,
    secant search) or ``"reference"`` (Clarabel, bisection); ``time_limit`` (s) gives up
    after that long, with status ``"solver_failure"``. With ``sensitivity``, the plan also
    says what loosening each limit by 1 % would save (``plan.sensitivity``); a problem with
    a ``requirement`` table is checked against it (``plan.requirement``)."""
    return Plan(_native.plan(_problem(problem), method, time_limit, sensitivity))


def compare(
    problem: Union[Problem, PathLike, Mapping[str, Any]],
    method: str = "fast",
    time_limit: Optional[float] = None,
) -> Comparison:
    """The minimum-time plan against bang-bang control and input shaping (ZV, ZVD, and EI
    with ``[robust]``), each judged on the same limits."""
    return Comparison(_native.compare(_problem(problem), method, time_limit))


def evaluate(
    problem: Union[Problem, PathLike, Mapping[str, Any]],
    trajectory: Union[PathLike, Mapping[str, Any]],
    position_tolerance: Optional[float] = None,
    velocity_tolerance: Optional[float] = None,
    method: str = "fast",
    time_limit: Optional[float] = None,
) -> Evaluation:
    """Judges a recorded motion against ``problem``'s limits and its minimum time.
    ``trajectory`` is a CSV path (columns ``t,x`` and optionally ``v,a,theta,omega,jerk``)
    or a dict of the same columns as arrays; for a two-axis problem the second axis's are
    ``y`` and ``v_y``, ``theta_y``, ... beside them. The tolerances (m, m/s) default to the
    command line's."""
    csv: Optional[str] = None
    columns: Optional[Dict[str, list]] = None
    if isinstance(trajectory, Mapping):
        columns = {
            str(k): np.asarray(v, dtype=np.float64).ravel().tolist()
            for k, v in trajectory.items()
        }
    elif isinstance(trajectory, (str, os.PathLike)):
        csv = os.fspath(trajectory)
    else:
        raise TypeError(
            f"trajectory must be a CSV path or a dict of arrays, not {type(trajectory).__name__}"
        )
    tolerances = {}
    if position_tolerance is not None:
        tolerances["position_tolerance"] = float(position_tolerance)
    if velocity_tolerance is not None:
        tolerances["velocity_tolerance"] = float(velocity_tolerance)
    text = _native.evaluate(
        _problem(problem),
        csv=csv,
        columns=columns,
        method=method,
        time_limit=time_limit,
        **tolerances,
    )
    return Evaluation(text)


def simulate(
    problem: Union[Problem, PathLike, Mapping[str, Any]],
    controller: str = "open_loop",
    method: str = "fast",
    time_limit: Optional[float] = None,
    replan_period: Optional[float] = None,
) -> Simulation:
    """Plans, then simulates the plan on the nonlinear crane (eq. 1): ``"open_loop"`` (the
    trolley moves as planned), ``"pd"`` (a force-driven trolley under PD control, with the
    masses, friction, gains and disturbance of the problem) or ``"replan"`` (the same trolley
    tracking a plan made again from the simulated state every ``replan_period`` seconds,
    default every sample). A two-axis problem runs open loop on the spherical pendulum."""
    return Simulation(
        _native.simulate(_problem(problem), controller, method, time_limit, replan_period)
    )
