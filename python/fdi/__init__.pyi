# Type stub of the fdi package (the compiled fdi._fdi and the wrappers of fdi/__init__.py). The
# attributes of the compiled classes are read-only.
import os
from typing import Iterable, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

Path = Union[str, os.PathLike[str]]
Point = Union[None, dict[str, float], Sequence[float], npt.ArrayLike]

class Error(Exception): ...

class InputError(Error):
    file: str
    key: str
    problem: str
    def __init__(self, file: str, key: str, problem: str) -> None: ...

class NumericalError(Error): ...

class StateSpace:
    """E x' = A x + B u, y = C x + D u (x[k+1] in discrete time); matrices are NumPy copies."""
    A: np.ndarray  # order x order
    E: np.ndarray  # order x order, the identity for a standard system
    B: np.ndarray  # order x len(inputs)
    C: np.ndarray  # len(outputs) x order
    D: np.ndarray  # len(outputs) x len(inputs)
    ts: float
    is_discrete: bool
    is_descriptor: bool
    order: int
    states: list[str]
    inputs: list[str]
    outputs: list[str]
    input_groups: dict[str, list[str]]  # 'u', 'd', 'w', 'f'
    output_groups: dict[str, list[str]]
    def input_indices(self, group: str) -> list[int]: ...

class Model:
    """A parametric plant model (fdi-model/1)."""
    @staticmethod
    def load(path: Path) -> Model: ...
    @staticmethod
    def parse(text: str, label: str) -> Model: ...
    @staticmethod
    def from_matrices(A: npt.ArrayLike, B: Optional[npt.ArrayLike] = None, C: Optional[npt.ArrayLike] = None,
                      D: Optional[npt.ArrayLike] = None, E: Optional[npt.ArrayLike] = None,
                      groups: Optional[dict[str, Sequence[int]]] = None, names: Optional[dict[str, Sequence[str]]] = None,
                      ts: float = 0.0, name: str = "from_matrices") -> Model: ...
    name: str
    source: str
    sha256: str
    ts: float
    states: list[str]
    outputs: list[str]
    def inputs(self, group: str) -> list[str]: ...
    faults: list[str]
    parameters: dict[str, float]
    uncertain: list[str]
    nominal: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    def state_space(self, params: Point = None) -> StateSpace: ...
    def at(self, params: Point) -> StateSpace: ...

class AchievableSignatures:
    faults: list[str]
    signatures: list[list[int]]
    nullspace_dim: list[int]
    nodes_visited: int

class Signatures(list[list[int]]):
    faults: list[str]
    nullspace_dim: list[int]
    nodes_visited: int
    signatures: list[list[int]]

def signatures(model: Model, strong: bool = False, freqs: Optional[Iterable[float]] = None, fdtol: float = 0.0,
               fdgaintol: float = 0.0) -> Signatures: ...

class ResidualGenerator:
    name: str
    Q: StateSpace   # inputs y then u, outputs the residual
    Rf: StateSpace  # faults -> r
    Rw: StateSpace  # noise -> r
    signature: list[int]
    strong_signature: list[int]
    fault_gain: list[float]
    fault_dc_gain: list[float]
    decoupling_residual: float
    order: int

class Design:
    faults: list[str]
    generators: list[ResidualGenerator]
    not_designed: list[str]
    sample_time: float
    def json(self) -> str: ...
    def write(self, path: Path) -> None: ...

def design(model: Model, faults: Optional[Sequence[str]] = None, decouple: Optional[Sequence[str]] = None,
           exclusive: bool = False, structure: Optional[Sequence[Sequence[int]]] = None, method: str = "exact",
           poles: Optional[Sequence[complex]] = None, sdeg: float = 0.0, strong: bool = False,
           freqs: Optional[Iterable[float]] = None, fdtol: float = 0.0, fdgaintol: float = 0.0, ts: float = 0.0,
           discretization: str = "zoh", prewarp: float = 0.0) -> Design: ...

class Selection:
    design: Design
    faults: list[str]
    signatures: list[list[int]]
    gamma: list[float]
    status: list[str]
    margin: list[float]
    ranking: list[int]
    selected: list[int]
    removed: list[int]
    isolation: list[list[int]]
    isolability_classes: list[list[str]]

def select(model: Model, output_scale: Optional[Sequence[float]] = None, poles: Optional[Sequence[complex]] = None,
           sdeg: float = 0.0, rank: str = "gamma", threads: int = 1, seed: int = 1, budget: int = 300,
           polish: int = 60, grid: int = 3, tune_budget: int = 200, ts: float = 0.0) -> Selection: ...

class Event:
    time: float
    kind: str  # 'detected', 'isolated', 'cleared'
    faults: list[str]

class RunOutput:
    events: list[Event]
    faults: list[str]
    rows: list[str]
    residual_names: list[str]
    fhat_names: list[str]
    thresholds: list[float]
    ts: float
    log_ts: float
    resampled: bool
    samples: int
    missing_samples: int
    invalid_samples: int
    time: np.ndarray          # (k,)
    residual: np.ndarray      # (k, len(residual_names))
    fhat: np.ndarray          # (k, len(fhat_names))
    value: np.ndarray         # (k, len(rows)): J per decision row
    bit: np.ndarray           # (k, len(rows)), 0/1
    detected: list[int]
    isolated: list[int]
    isolated_set: np.ndarray  # (k, len(faults)), 0/1
    indicator: np.ndarray     # (k, len(faults))
    flags: list[int]

class StepOutput:
    time: float
    flags: int
    residual: np.ndarray  # every generator's r, concatenated
    fhat: np.ndarray
    value: np.ndarray     # J per decision row
    bit: list[int]
    indicator: np.ndarray
    isolated_set: list[int]
    detected: bool
    isolated: bool
    events: list[Event]   # of this step

class Runtime:
    def __init__(self, design: Union[Path, Design]) -> None: ...
    signals: list[str]
    faults: list[str]
    sample_time: float
    has_arr: bool
    source: str
    def run(self, samples: npt.ArrayLike, time: Optional[npt.ArrayLike] = None, trace: bool = True) -> RunOutput: ...
    def replay(self, log: Path, resample: bool = False, trace: bool = True) -> RunOutput: ...
    def step(self, sample: npt.ArrayLike, t: Optional[float] = None) -> StepOutput: ...
    def reset(self) -> None: ...
