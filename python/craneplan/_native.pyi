"""Type stubs of craneplan's extension module (python/src/lib.rs)."""

from typing import Dict, List, Optional

__version__: str

class ProblemError(ValueError):
    """A problem, an option or a recording craneplan cannot use."""

class Problem:
    @staticmethod
    def from_toml(path: str) -> Problem: ...
    @staticmethod
    def from_json(text: str) -> Problem: ...
    def to_json(self) -> str: ...

def plan(
    problem: Problem,
    method: str = "fast",
    time_limit: Optional[float] = None,
    sensitivity: bool = False,
) -> str: ...
def compare(
    problem: Problem, method: str = "fast", time_limit: Optional[float] = None
) -> str: ...
def evaluate(
    problem: Problem,
    csv: Optional[str] = None,
    columns: Optional[Dict[str, List[float]]] = None,
    position_tolerance: float = ...,
    velocity_tolerance: float = ...,
    method: str = "fast",
    time_limit: Optional[float] = None,
) -> str: ...
def simulate(
    problem: Problem,
    controller: str = "open_loop",
    method: str = "fast",
    time_limit: Optional[float] = None,
    replan_period: Optional[float] = None,
) -> str: ...
