"""bks — Bernstein-family operators, α-β-γ observer tuning and robot control, from Python.

The Python face of the Rust toolkit (the ``bks`` command line, DESIGN §3): the same numbers and the
same one-line error messages, on numpy arrays.

* operators (SPEC §2): :class:`Operator` (``.approx``, ``.moments``), :func:`table1`;
* observer tuning (SPEC §3): :func:`tune`;
* dynamics (SPEC §4, plant (1)): :func:`rnea`, :func:`mass_matrix`, :func:`gravity`,
  :func:`forward_dynamics`, :func:`dynamics`;
* simulation and studies (SPEC §4–§5): :func:`simulate`, :func:`loop_analysis`, :func:`sweep`,
  :func:`validate`.

Every bad input raises :class:`ValueError` whose message is the line ``bks`` prints on stderr
(after ``bks: ``), naming the flag (``--n``, ``--lambdas``, ``--x``, …) and the allowed range.
Parameters are the command line's flags with ``_`` for ``-`` (``stancu_a`` is ``--stancu-a``).
Long calls release the GIL.
"""

from __future__ import annotations

import json as _json
import os as _os
from typing import Any, Callable, Mapping, Sequence, Union

import numpy as _np

from . import _native

__all__ = [
    "Operator",
    "Result",
    "Simulation",
    "cli",
    "dynamics",
    "forward_dynamics",
    "gravity",
    "loop_analysis",
    "mass_matrix",
    "rnea",
    "simulate",
    "sweep",
    "table1",
    "tune",
    "validate",
]

ArrayLike = Union[float, Sequence[float], _np.ndarray]


def _num(v: Any) -> str:
    """A number as text that Rust parses back to the same f64 (Python's shortest repr)."""
    if isinstance(v, (bool, _np.bool_)):
        raise TypeError(f"expected a number, got {v!r}")
    if isinstance(v, (int, _np.integer)):
        return str(int(v))
    return repr(float(v))


def _list(v: Any) -> str:
    a = _np.asarray(v)
    if a.ndim == 0:
        return _num(a.item())
    return ",".join(_num(e) for e in a.reshape(-1).tolist())


def _flags(params: Mapping[str, Any]) -> list[str]:
    """Keyword arguments as command-line flags: ``stancu_a=0.5`` → ``--stancu-a=0.5``; ``True``
    → the bare flag; ``False``/``None`` → omitted; sequences → comma-separated lists."""
    argv: list[str] = []
    for key, v in params.items():
        flag = "--" + key.replace("_", "-")
        if v is None:
            continue
        if isinstance(v, (bool, _np.bool_)):
            if v:
                argv.append(flag)
            continue
        elif isinstance(v, (str, _os.PathLike)):
            argv.append(f"{flag}={_os.fspath(v)}")
        elif isinstance(v, (list, tuple, _np.ndarray)):
            argv.append(f"{flag}={_list(v)}")
        else:
            argv.append(f"{flag}={_num(v)}")
    return argv


def _to_numpy(v: Any) -> Any:
    """JSON lists of numbers → float64 arrays (``null`` → NaN), objects → :class:`Result`."""
    if isinstance(v, dict):
        return Result(v)
    if isinstance(v, list):
        if v and all(isinstance(e, dict) for e in v):
            return [Result(e) for e in v]
        try:
            a = _np.array(v, dtype=float)
        except (TypeError, ValueError):
            return v
        if a.dtype == object:
            return v
        if v and all(isinstance(e, bool) for e in v):
            return _np.array(v, dtype=bool)
        return a
    return v


class Result:
    """A command's JSON object with attribute access; lists of numbers are numpy arrays
    (``null`` entries become NaN). ``.json`` is the untouched object, as ``bks … --json``
    prints it; ``r["key"]`` and ``"key" in r`` work as on that dict."""

    def __init__(self, obj: dict):
        self.json = obj
        for k, v in obj.items():
            setattr(self, k, _to_numpy(v))

    def __getitem__(self, key: str) -> Any:
        return getattr(self, key)

    def __contains__(self, key: str) -> bool:
        return key in self.json

    def keys(self):
        return self.json.keys()

    def __repr__(self) -> str:
        return f"Result({', '.join(self.json)})"


def cli(*args: str) -> dict:
    """Runs a ``bks`` subcommand in-process with ``--json`` and returns its JSON object as a
    dict, e.g. ``bks.cli("tune", "--s", "0.55")``. Errors: :class:`ValueError` with the line
    the binary prints."""
    argv = [str(a) for a in args]
    if "--json" not in argv:
        argv.append("--json")
    return _json.loads(_native.run_cli(argv))


def _points(x: ArrayLike) -> tuple[_np.ndarray, tuple]:
    a = _np.asarray(x, dtype=_np.float64)
    return _np.ascontiguousarray(a.reshape(-1)), a.shape


class Operator:
    """An operator L_n of SPEC §2, e.g. ``Operator("bks", 6, lambdas=[-2, 4, 5.5, 4, -2])``.

    ``name`` ∈ bernstein, bk, ks, q-bk, alpha-bk, lambda-bk, bks, stancu; ``params`` are
    ``bks approx``'s flags: ``stancu_a``, ``stancu_b``, ``lambdas``, ``shape_alpha``,
    ``shape_lambda``, ``q``, ``polya``, ``node_beta``, ``node_gamma``, ``schurer_p``,
    ``allow_nonpositive``, ``allow_large``. Validated at construction (``ValueError``).
    """

    def __init__(self, name: str, n: int, **params: Any):
        self._argv = ["--operator", str(name), "--n", str(n)] + _flags(params)
        self._op = _native.Operator(self._argv)

    @property
    def name(self) -> str:
        """Operator name."""
        return self._op.name

    @property
    def n(self) -> int:
        """Index n (m for stancu)."""
        return self._op.n

    @property
    def degree(self) -> int:
        """Degree of the coefficient form."""
        return self._op.degree

    @property
    def positive(self) -> bool:
        """Whether the basis is non-negative on [0, 1]."""
        return self._op.positive

    @property
    def params(self) -> dict:
        """The parameters (the ``params`` object of ``bks approx --json``)."""
        return _json.loads(self._op.params_json)

    def approx(self, f: Union[Callable[[float], float], str, tuple], x: ArrayLike) -> _np.ndarray:
        """L_n(f; x) as a float64 array of x's shape.

        ``f`` is a callable f(t) → float (called once per functional/quadrature node while the
        operator is reduced to its coefficient form, never per x), a ``(t, f)`` pair of sample
        arrays (the piecewise-linear interpolant, as ``bks approx --samples``), or a
        ``--function`` expression string in x. ``x``: any array-like of points in [0, 1]
        (lists, float32, non-contiguous arrays are converted); the evaluation releases the GIL.
        """
        xs, shape = _points(x)
        if isinstance(f, str):
            out = self._op.approx_expr(f, xs)
        elif callable(f):
            out = self._op.approx_callable(f, xs)
        elif isinstance(f, (tuple, list)) and len(f) == 2:
            t = _np.asarray(f[0], dtype=_np.float64).reshape(-1).tolist()
            v = _np.asarray(f[1], dtype=_np.float64).reshape(-1).tolist()
            out = self._op.approx_samples(t, v, xs)
        else:
            raise TypeError("f: expected a callable, a (t, f) pair of sample arrays or an expression string")
        return out.reshape(shape)

    def moments(self, x: ArrayLike) -> Result:
        """``bks moments``: K(e_k; x), k = 0..4, applied and closed form (SPEC §2.3).
        ``.applied`` and ``.closed_form`` have shape (len(x), 5)."""
        xs, _ = _points(x)
        return Result(cli("moments", *self._argv, f"--x={_list(xs)}"))

    def __repr__(self) -> str:
        return repr(self._op)


def table1(
    functions: Union[str, Sequence[str], None] = None, n: Union[int, Sequence[int]] = (6, 40), **params: Any
) -> Result:
    """``bks table1``: Table 1 of the paper as a procedure (``.rows``: one :class:`Result` per
    operator × n × function). ``functions``: expressions in x (default: the paper's);
    ``params``: ``optimize``, ``grid``, ``stancu_a``, ``stancu_b``, ``bks_paper_like``,
    ``lambda_range``, ``objective``, ``curves``, ``curves_n_max``, ``allow_large``."""
    if isinstance(functions, str):
        functions = [functions]
    argv = ["table1", f"--n={_list(n)}"]
    for f in functions or []:
        argv.append(f"--function={f}")
    return Result(cli(*argv, *_flags(params)))


class Tuning(Result):
    """``bks tune``'s design: ``.s, .tracking_index, .alpha, .beta, .gamma, .gain`` (K, shape 3),
    ``.poles`` (complex, shape 3), ``.pole_moduli``, ``.spectral_radius``, ``.stable``,
    ``.dc_gain``, ``.jury_stable``, ``.variance_reduction``."""

    def __init__(self, obj: dict):
        super().__init__(obj)
        p = _np.asarray(obj["poles"], dtype=float).reshape(-1, 2)
        self.poles = p[:, 0] + 1j * p[:, 1]


def tune(s: float | None = None, lam: float | None = None, dt: float = 1e-3) -> Tuning:
    """``bks tune``: the one-knob α-β-γ design (SPEC §3) from s (0 < s < 1) or the tracking
    index λ > 0 (give exactly one), sampling period ``dt`` s."""
    return Tuning(cli("tune", *_flags({"s": s, "lambda": lam, "dt": dt})))


def _rows(a: Any) -> _np.ndarray:
    return _np.asarray(a, dtype=_np.float64)


def _robot(robot: Union[str, _os.PathLike]) -> str:
    return _os.fspath(robot)


def dynamics(
    robot: Union[str, _os.PathLike],
    q: ArrayLike,
    qd: ArrayLike,
    qdd: ArrayLike | None = None,
    tau: ArrayLike | None = None,
    friction: bool = True,
) -> Result:
    """``bks dynamics`` at one state: inverse (``qdd``) or forward (``tau``) dynamics of a preset
    (``puma560``, ``planar2``) or a TOML model file, with ``.mass_matrix`` and ``.gravity``."""
    return Result(
        cli(
            "dynamics",
            f"--robot={_robot(robot)}",
            *_flags({"q": _rows(q), "qd": _rows(qd), "qdd": qdd, "tau": tau, "no_friction": not friction}),
        )
    )


def _batched(fn: Callable[..., _np.ndarray], *arrays: ArrayLike) -> _np.ndarray:
    """Applies ``fn`` to one state (1-D arrays) or to each row of 2-D arrays (N states)."""
    a = [_rows(x) for x in arrays]
    if all(x.ndim == 1 for x in a):
        return fn(*a)
    if all(x.ndim == 2 for x in a) and len({x.shape[0] for x in a}) == 1:
        return _np.stack([fn(*row) for row in zip(*a)])
    raise ValueError("q, qd, …: expected 1-D arrays (one state) or 2-D arrays of equal row count (N states)")


def rnea(robot, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike, friction: bool = True) -> _np.ndarray:
    """Inverse dynamics τ = M(q)q̈ + C(q,q̇)q̇ + G(q) + F(q̇) (plant (1), armature G²J_m
    included; ``friction=False`` drops F). 2-D inputs: one row per state."""
    return _batched(lambda a, b, c: dynamics(robot, a, b, qdd=c, friction=friction).tau, q, qd, qdd)


def forward_dynamics(robot, q: ArrayLike, qd: ArrayLike, tau: ArrayLike, friction: bool = True) -> _np.ndarray:
    """Forward dynamics q̈ = M(q)⁻¹(τ − C q̇ − G − F). 2-D inputs: one row per state."""
    return _batched(lambda a, b, c: dynamics(robot, a, b, tau=c, friction=friction).qdd, q, qd, tau)


def mass_matrix(robot, q: ArrayLike) -> _np.ndarray:
    """Joint-space mass matrix M(q) (armature included), shape (dof, dof) or (N, dof, dof)."""
    return _batched(lambda a: dynamics(robot, a, _np.zeros_like(a), qdd=_np.zeros_like(a)).mass_matrix, q)


def gravity(robot, q: ArrayLike) -> _np.ndarray:
    """Gravity load G(q), shape (dof,) or (N, dof)."""
    return _batched(lambda a: dynamics(robot, a, _np.zeros_like(a), qdd=_np.zeros_like(a)).gravity, q)


class Simulation(Result):
    """``bks simulate``'s JSON (``.metrics``, ``.case``, ``.controller``, …) plus the recording:
    ``.t`` (samples,) and ``.signals[name]`` of shape (samples, dof) for q, qd, q_meas, q_d,
    qd_d, qdd_d, tau, tau_d, u, d, d_hat (also as attributes ``.q``, ``.tau``, …)."""

    def __init__(self, obj: dict, t: _np.ndarray, signals: dict):
        super().__init__(obj)
        self.t = t
        self.signals = signals
        for k, v in signals.items():
            setattr(self, k, v)


def simulate(
    scenario: Union[int, str, _os.PathLike],
    controller: str | None = None,
    *,
    loop: str | None = None,
    noise: bool = False,
    duration: float | None = None,
    allow_large: bool = False,
) -> Simulation:
    """``bks simulate``: one closed-loop run (SPEC §4). ``scenario``: 1..4 (the reference run with
    that disturbance case, ``--case``) or a scenario TOML path; ``controller``: pd, raw,
    bks-smooth, bks-adaptive, tdo-smc, ndob, oracle, bks-predict, bks-composite, boxcar,
    lsq-predict. Returns the metrics and the whole recording as numpy arrays; GIL released."""
    if isinstance(scenario, (int, _np.integer)) and not isinstance(scenario, bool):
        src = [f"--case={int(scenario)}"]
    else:
        src = [f"--scenario={_os.fspath(scenario)}"]
    argv = src + _flags(
        {"controller": controller, "loop": loop, "noise": noise, "duration": duration, "allow_large": allow_large}
    )
    text, t, signals = _native.simulate(argv + ["--json"])
    return Simulation(_json.loads(text), t, signals)


class LoopAnalysis(Result):
    """``bks loop``'s analysis; ``.poles`` complex (by decreasing modulus),
    ``.frequency_response.freq_hz`` / ``.magnitude`` arrays."""

    def __init__(self, obj: dict):
        super().__init__(obj)
        p = _np.asarray(obj["poles"], dtype=float).reshape(-1, 2)
        self.poles = p[:, 0] + 1j * p[:, 1]


def loop_analysis(
    controller: str, loop: str = "paper", s: float | None = None, window: int | None = None, dt: float = 1e-3
) -> LoopAnalysis:
    """``bks loop``: linear closed-loop analysis of a paper-family controller (poles, spectral
    radius, stability, |E/D|(f), DC gain, group delay)."""
    return LoopAnalysis(cli("loop", *_flags({"loop": loop, "controller": controller, "s": s, "window": window, "dt": dt})))


def sweep(plan: Union[str, _os.PathLike], out: Union[str, _os.PathLike], shard: str | None = None, resume: bool = False) -> Result:
    """``bks sweep PLAN --out DIR``: a parameter study (writes DIR/cells.jsonl, summary.json, …);
    ``shard="I/N"`` runs one shard. Returns the command's JSON; GIL released."""
    return Result(cli("sweep", _os.fspath(plan), *_flags({"out": out, "shard": shard, "resume": resume})))


def validate(out: Union[str, _os.PathLike] = "target/bks-report", quick: bool = False, seeds: int | None = None) -> Result:
    """``bks validate``: the whole validation suite; writes the report into ``out`` and returns
    the summary (``.claims``: one :class:`Result` per claim with ``.id``, ``.verdict``, …)."""
    return Result(cli("validate", *_flags({"out": out, "quick": quick, "seeds": seeds})))
