"""Type stubs of the native module ``bks._native`` (PyO3; see python/src/lib.rs)."""

import numpy as np
import numpy.typing as npt
from typing import Callable

def run_cli(argv: list[str]) -> str:
    """Runs one ``bks`` subcommand (argv without the program name, ``--json`` included) and
    returns the JSON text it prints; ValueError with the binary's one line on error."""

def simulate(argv: list[str]) -> tuple[str, npt.NDArray[np.float64], dict[str, npt.NDArray[np.float64]]]:
    """``bks simulate ARGV``: (JSON text, sample times, signals of shape (samples, dof))."""

class Operator:
    """An operator of bks-operators built from ``bks approx``'s operator flags."""

    def __init__(self, argv: list[str]) -> None: ...
    @property
    def name(self) -> str: ...
    @property
    def n(self) -> int: ...
    @property
    def degree(self) -> int: ...
    @property
    def positive(self) -> bool: ...
    @property
    def params_json(self) -> str: ...
    def approx_callable(
        self, f: Callable[[float], float], x: npt.NDArray[np.float64]
    ) -> npt.NDArray[np.float64]: ...
    def approx_samples(
        self, t: list[float], f: list[float], x: npt.NDArray[np.float64]
    ) -> npt.NDArray[np.float64]: ...
    def approx_expr(self, expr: str, x: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...
