"""Type stubs of the public ``bks`` API (the implementation and docstrings: bks/__init__.py)."""

import os
from typing import Any, Callable, Sequence, Union

import numpy as np
import numpy.typing as npt

ArrayLike = Union[float, Sequence[float], npt.NDArray[Any]]
PathLike = Union[str, os.PathLike[str]]
F64 = npt.NDArray[np.float64]

class Result:
    json: dict[str, Any]
    def __init__(self, obj: dict[str, Any]) -> None: ...
    def __getitem__(self, key: str) -> Any: ...
    def __contains__(self, key: str) -> bool: ...
    def keys(self) -> Any: ...
    def __getattr__(self, name: str) -> Any: ...

class Tuning(Result):
    s: float
    tracking_index: float
    dt: float
    alpha: float
    beta: float
    gamma: float
    gain: F64
    poles: npt.NDArray[np.complex128]
    pole_moduli: F64
    spectral_radius: float
    stable: bool
    dc_gain: float
    jury_stable: bool

class LoopAnalysis(Result):
    poles: npt.NDArray[np.complex128]
    spectral_radius: float
    stable: bool

class Simulation(Result):
    t: F64
    signals: dict[str, F64]
    q: F64
    q_d: F64
    tau: F64
    d: F64
    d_hat: F64
    metrics: Result

class Operator:
    def __init__(self, name: str, n: int, **params: Any) -> None: ...
    @property
    def name(self) -> str: ...
    @property
    def n(self) -> int: ...
    @property
    def degree(self) -> int: ...
    @property
    def positive(self) -> bool: ...
    @property
    def params(self) -> dict[str, Any]: ...
    def approx(
        self, f: Union[Callable[[float], float], str, tuple[ArrayLike, ArrayLike]], x: ArrayLike
    ) -> F64: ...
    def moments(self, x: ArrayLike) -> Result: ...

def cli(*args: str) -> dict[str, Any]: ...
def table1(
    functions: Union[str, Sequence[str], None] = ..., n: Union[int, Sequence[int]] = ..., **params: Any
) -> Result: ...
def tune(s: float | None = ..., lam: float | None = ..., dt: float = ...) -> Tuning: ...
def dynamics(
    robot: PathLike,
    q: ArrayLike,
    qd: ArrayLike,
    qdd: ArrayLike | None = ...,
    tau: ArrayLike | None = ...,
    friction: bool = ...,
) -> Result: ...
def rnea(robot: PathLike, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike, friction: bool = ...) -> F64: ...
def forward_dynamics(robot: PathLike, q: ArrayLike, qd: ArrayLike, tau: ArrayLike, friction: bool = ...) -> F64: ...
def mass_matrix(robot: PathLike, q: ArrayLike) -> F64: ...
def gravity(robot: PathLike, q: ArrayLike) -> F64: ...
def simulate(
    scenario: Union[int, PathLike],
    controller: str | None = ...,
    *,
    loop: str | None = ...,
    noise: bool = ...,
    duration: float | None = ...,
    allow_large: bool = ...,
) -> Simulation: ...
def loop_analysis(
    controller: str, loop: str = ..., s: float | None = ..., window: int | None = ..., dt: float = ...
) -> LoopAnalysis: ...
def sweep(plan: PathLike, out: PathLike, shard: str | None = ..., resume: bool = ...) -> Result: ...
def validate(out: PathLike = ..., quick: bool = ..., seeds: int | None = ...) -> Result: ...
