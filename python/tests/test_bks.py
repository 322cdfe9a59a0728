"""pytest suite of the Python bindings (issue 19).

* Values equal the `bks` binary's JSON (the same library code: compared exactly, `==`, except
  where a Python callable replaces the CLI's expression evaluator — see TOL_LIBM).
* numpy handling: lists, float32, non-contiguous and 2-D arrays.
* Bad input: ValueError with the binary's stderr line (after `bks: `).
* Independent peers: python-control (α-β-γ transfer function poles, DC gain) and the Robotics
  Toolbox for Python (PUMA 560 inverse/forward dynamics, mass matrix, gravity).
"""

import json
import math
import pathlib
import threading
import time

import numpy as np
import pytest

import bks

EPS = np.finfo(float).eps

# A Python callable math.exp and the CLI's `exp(x)` (Rust f64::exp) may differ by 1 ulp at a node;
# every operator here is a positive partition of unity, so L_n differs by at most
# max|Δf| ≤ 1 ulp · max|f| per node, plus re-rounding of the same sums: 4 ε · max|f|.
TOL_LIBM = 4 * EPS

# Robotics Toolbox vs our RNEA: the same model summed in a different order. The recursion does
# O(10^3) flops with intermediates up to ~10^2 N·m (link 2's gravity moment), so the rounding
# differences are bounded by ~10^3 · ε · 10^2 ≈ 2.2e-11 N·m.
TOL_RTB_TAU = 1e3 * EPS * 1e2
# Mass matrix entries are ≤ ~5 kg·m² with the same order of operations: 10^3 · ε · 5.
TOL_RTB_M = 1e3 * EPS * 5
# Forward dynamics solves with M (condition number < 1e3 at these states): τ error × cond.
TOL_RTB_QDD = TOL_RTB_TAU * 1e3

X = np.linspace(0.0, 1.0, 11)
LIST = lambda v: ",".join(repr(float(e)) for e in np.ravel(v))  # noqa: E731

OPERATORS = [
    ("bernstein", 10, {}, []),
    ("bk", 6, {}, []),
    ("ks", 8, {"stancu_a": 0.2, "stancu_b": 0.5}, ["--stancu-a=0.2", "--stancu-b=0.5"]),
    ("q-bk", 7, {"q": 0.9}, ["--q=0.9"]),
    ("alpha-bk", 6, {"shape_alpha": 0.5}, ["--shape-alpha=0.5"]),
    ("lambda-bk", 6, {"shape_lambda": -1.0}, ["--shape-lambda=-1.0"]),
    ("bks", 6, {}, []),
    ("bks", 6, {"lambdas": [-2, 4, 5.5, 4, -2]}, ["--lambdas=-2,4,5.5,4,-2"]),
    ("stancu", 9, {"polya": 0.01, "node_beta": 0.5, "node_gamma": 1.0, "schurer_p": 2},
     ["--polya=0.01", "--node-beta=0.5", "--node-gamma=1.0", "--schurer-p=2"]),
]


def cli_op(name, n, flags):
    return ["--operator", name, "--n", str(n), *flags]


# ---------------------------------------------------------------- operators vs the CLI

@pytest.mark.parametrize("name,n,params,flags", OPERATORS)
def test_approx_expression_equals_cli_exactly(bks_cli, name, n, params, flags):
    op = bks.Operator(name, n, **params)
    got = op.approx("exp(x) * sin(3.0 * x)", X)
    ref = bks_cli.json("approx", *cli_op(name, n, flags), "--function", "exp(x) * sin(3.0 * x)", f"--x={LIST(X)}")
    assert got.dtype == np.float64 and got.shape == X.shape
    assert got.tolist() == ref["value"]
    assert op.name == ref["operator"] and op.n == ref["n"] and op.degree == ref["degree"]
    assert op.params == ref["params"] and op.positive == ref["positive"]


@pytest.mark.parametrize("name,n,params,flags", OPERATORS)
def test_approx_callable_equals_cli(bks_cli, name, n, params, flags):
    op = bks.Operator(name, n, **params)
    got = op.approx(math.exp, X)
    ref = np.array(bks_cli.json("approx", *cli_op(name, n, flags), "--function", "exp(x)", f"--x={LIST(X)}")["value"])
    assert np.max(np.abs(got - ref)) <= TOL_LIBM * math.e


def test_approx_samples_equals_cli_exactly(bks_cli, tmp_path):
    t = np.linspace(0, 1, 17)
    f = np.cos(5 * t) + t**2
    csv = tmp_path / "s.csv"
    csv.write_text("t,f\n" + "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(t, f)))
    op = bks.Operator("ks", 12, stancu_a=0.1, stancu_b=0.3)
    got = op.approx((t, f), X)
    ref = bks_cli.json("approx", *cli_op("ks", 12, ["--stancu-a=0.1", "--stancu-b=0.3"]), "--samples", str(csv), f"--x={LIST(X)}")
    assert got.tolist() == ref["value"]
    # lists and float32 sample arrays are accepted (float32 converts exactly to float64)
    t32, f32 = t.astype(np.float32), f.astype(np.float32)
    assert np.array_equal(op.approx((list(t32), f32), X), op.approx((t32.astype(float), f32.astype(float)), X))


def test_moments_equal_cli_exactly(bks_cli):
    op = bks.Operator("alpha-bk", 9, shape_alpha=0.3, stancu_a=0.1, stancu_b=0.2)
    m = op.moments([0.0, 0.25, 0.9])
    ref = bks_cli.json("moments", *cli_op("alpha-bk", 9, ["--shape-alpha=0.3", "--stancu-a=0.1", "--stancu-b=0.2"]), "--x=0.0,0.25,0.9")
    assert m.json == ref
    assert m.applied.shape == (3, 5) and m.closed_form.shape == (3, 5)
    assert np.max(np.abs(m.applied - m.closed_form)) < 1e-13  # the library's own oracle, echoed


def test_table1_equals_cli(bks_cli):
    t = bks.table1(functions=["exp(x)"], n=[6])
    ref = bks_cli.json("table1", "--function=exp(x)", "--n=6")
    assert t.json == ref
    assert len(t.rows) == len(ref["rows"]) and all(r.n == 6 for r in t.rows)


def test_an_expression_over_budget_does_not_poison_later_calls():
    # The CLI's expression work budget is a per-process flag; one over-budget expression in a
    # Python session used to make every later table1 call fail ("needs more than 50000000
    # expression-node evaluations"), as a fresh `bks` process never would.
    with pytest.raises(ValueError, match="node evaluations"):
        bks.Operator("bk", 10000).approx("+".join(["sin(x)"] * 200), [0.5])
    assert len(bks.table1(functions=["exp(x)"], n=[6]).rows) == 6


# ---------------------------------------------------------------- the callable contract

def test_callable_is_called_per_node_never_per_x():
    op = bks.Operator("bks", 6)
    calls = []

    def f(t):
        calls.append(t)
        return math.sin(2 * math.pi * t)

    op.approx(f, np.linspace(0, 1, 10))
    few = len(calls)
    calls.clear()
    op.approx(f, np.linspace(0, 1, 100_000))
    assert len(calls) == few  # independent of the number of x
    assert 0 < few < 2000  # one call per quadrature node of the 7 cells, not per point


def test_callable_exception_propagates_unchanged():
    class Boom(RuntimeError):
        pass

    def f(t):
        if t > 0.5:
            raise Boom("at t")
        return t

    with pytest.raises(Boom):
        bks.Operator("bk", 6).approx(f, X)
    with pytest.raises(TypeError):
        bks.Operator("bk", 6).approx(lambda t: "a string", X)


def test_callable_nonfinite_value_is_value_error():
    with pytest.raises(ValueError, match=r"^--function: f\([0-9.]+\) = inf is not finite$"):
        bks.Operator("bk", 6).approx(lambda t: math.inf if t > 0.5 else t, X)


# ---------------------------------------------------------------- numpy handling

def test_x_dtypes_shapes_and_strides():
    op = bks.Operator("bks", 6)
    ref = op.approx("exp(x)", X)
    assert op.approx("exp(x)", X.tolist()).tolist() == ref.tolist()
    assert op.approx("exp(x)", tuple(X)).tolist() == ref.tolist()
    x32 = X.astype(np.float32)
    assert op.approx("exp(x)", x32).tolist() == op.approx("exp(x)", x32.astype(np.float64)).tolist()
    wide = np.zeros(2 * X.size)
    wide[::2] = X
    strided = wide[::2]
    assert not strided.flags.c_contiguous
    assert op.approx("exp(x)", strided).tolist() == ref.tolist()
    grid = X[:10].reshape(2, 5)
    out = op.approx("exp(x)", grid)
    assert out.shape == (2, 5) and out.ravel().tolist() == ref[:10].tolist()
    assert op.approx("exp(x)", grid.T).shape == (5, 2)  # Fortran-ordered view
    assert op.approx("exp(x)", grid.T).tolist() == out.T.tolist()
    s = op.approx("exp(x)", 0.5)
    assert s.shape == () and float(s) == ref[5]
    assert op.approx("exp(x)", np.array([])).shape == (0,)


# ---------------------------------------------------------------- bad input → the CLI's line

@pytest.mark.parametrize(
    "make,cli_args",
    [
        (lambda: bks.Operator("nope", 6), ["--operator", "nope", "--n", "6", "--function", "x", "--x", "0.5"]),
        (lambda: bks.Operator("bks", 6, lambdas=[-2, 4, 11, 4, -2]),
         ["--operator", "bks", "--n", "6", "--lambdas=-2,4,11,4,-2", "--function", "x", "--x", "0.5"]),
        (lambda: bks.Operator("q-bk", 6), ["--operator", "q-bk", "--n", "6", "--function", "x", "--x", "0.5"]),
        (lambda: bks.Operator("q-bk", 6, q=1.5), ["--operator", "q-bk", "--n", "6", "--q=1.5", "--function", "x", "--x", "0.5"]),
        (lambda: bks.Operator("bk", 6, q=0.5), ["--operator", "bk", "--n", "6", "--q=0.5", "--function", "x", "--x", "0.5"]),
        (lambda: bks.Operator("bk", 6, bogus=1), ["--operator", "bk", "--n", "6", "--bogus=1", "--function", "x", "--x", "0.5"]),
        (lambda: bks.Operator("bk", -3), ["--operator", "bk", "--n", "-3", "--function", "x", "--x", "0.5"]),
        (lambda: bks.Operator("bk", 10**6), ["--operator", "bk", "--n", "1000000", "--function", "x", "--x", "0.5"]),
        (lambda: bks.Operator("bk", 6).approx("exp(x)", [0.5, 1.5]),
         ["--operator", "bk", "--n", "6", "--function", "exp(x)", "--x", "0.5,1.5"]),
        (lambda: bks.Operator("bk", 6).approx("exp(", [0.5]), ["--operator", "bk", "--n", "6", "--function", "exp(", "--x", "0.5"]),
    ],
)
def test_operator_errors_are_the_cli_line(bks_cli, make, cli_args):
    expected = bks_cli.error("approx", *cli_args)
    with pytest.raises(ValueError) as e:
        make()
    assert str(e.value) == expected


def test_x_nan_and_samples_errors():
    op = bks.Operator("bk", 6)
    with pytest.raises(ValueError, match=r"^--x: item 2 is NaN; allowed: \[0, 1\]$"):
        op.approx(math.exp, [0.1, math.nan])
    with pytest.raises(ValueError, match=r"^--samples: "):
        op.approx(([0.0, 0.5, 0.4, 1.0], [1, 2, 3, 4]), X)  # t not increasing
    with pytest.raises(TypeError):
        op.approx(42, X)


@pytest.mark.parametrize(
    "call,cli_args",
    [
        (lambda: bks.tune(s=1.5), ["tune", "--s=1.5"]),
        (lambda: bks.tune(lam=-1.0), ["tune", "--lambda=-1.0"]),
        (lambda: bks.tune(), ["tune"]),
        (lambda: bks.tune(s=0.5, lam=1.0), ["tune", "--s=0.5", "--lambda=1.0"]),
        (lambda: bks.tune(s=0.5, dt=0.0), ["tune", "--s=0.5", "--dt=0.0"]),
        (lambda: bks.rnea("puma560", [0] * 5, [0] * 6, [0] * 6), ["dynamics", "--robot=puma560", "--q=0,0,0,0,0", "--qd=0,0,0,0,0,0", "--qdd=0,0,0,0,0,0"]),
        (lambda: bks.rnea("nosuchrobot", [0], [0], [0]), ["dynamics", "--robot=nosuchrobot", "--q=0", "--qd=0", "--qdd=0"]),
        (lambda: bks.simulate(7), ["simulate", "--case=7"]),
        (lambda: bks.simulate(1, "nope"), ["simulate", "--case=1", "--controller=nope"]),
        (lambda: bks.loop_analysis("bks-smooth", s=2.0), ["loop", "--loop=paper", "--controller=bks-smooth", "--s=2.0", "--dt=0.001"]),
        (lambda: bks.sweep("/nonexistent/plan.toml", "/tmp/x"), ["sweep", "/nonexistent/plan.toml", "--out=/tmp/x"]),
        (lambda: bks.validate(out="/proc/bks-report", quick=True), ["validate", "--out=/proc/bks-report", "--quick"]),
    ],
)
def test_command_errors_are_the_cli_line(bks_cli, call, cli_args):
    expected = bks_cli.error(*cli_args)
    with pytest.raises(ValueError) as e:
        call()
    assert str(e.value) == expected


# ---------------------------------------------------------------- tuning

@pytest.mark.parametrize("kw,flags", [({"s": 0.55}, ["--s=0.55"]), ({"lam": 0.2, "dt": 2e-3}, ["--lambda=0.2", "--dt=0.002"])])
def test_tune_equals_cli(bks_cli, kw, flags):
    t = bks.tune(**kw)
    ref = bks_cli.json("tune", *flags)
    assert t.json == ref
    assert t.gain.shape == (3,) and t.gain.tolist() == ref["gain"]
    assert t.poles.dtype == np.complex128
    assert [[p.real, p.imag] for p in t.poles] == ref["poles"]
    assert t.stable is True and t.dc_gain == ref["dc_gain"]


def test_tune_golden_row():
    # SPEC §3 golden row (s = 0.55, T = 1 ms), from the paper's closed forms.
    t = bks.tune(s=0.55)
    assert np.allclose(t.gain, [0.6975, 405.0, 117580.6451612903], rtol=1e-13, atol=0)
    assert np.allclose(sorted(t.poles, key=lambda z: z.imag), [0.644354838710 - 0.367160512353j, 0.55, 0.644354838710 + 0.367160512353j], atol=1e-12)


@pytest.mark.parametrize("s", [0.05, 0.3, 0.55, 0.9])
def test_tune_poles_match_python_control(s):
    control = pytest.importorskip("control")  # installed by python/ci.sh; a missing peer is a skip only outside CI
    t = bks.tune(s=s, dt=1e-3)
    T = t.dt
    F = np.array([[1, T, T * T / 2], [0, 1, T], [0, 0, 1]])
    H = np.array([[1.0, 0, 0]])
    K = t.gain.reshape(3, 1)
    A = (np.eye(3) - K @ H) @ F  # filtered estimate x_k = (I−KH)F x_{k−1} + K z_k (SPEC §3)
    sys = control.ss(A, K, H, 0, T)
    tf = control.ss2tf(sys)
    theirs = np.sort_complex(np.asarray(tf.poles(), dtype=complex))
    ours = np.sort_complex(t.poles)
    # Poles from a cubic's roots: a simple root moves by O(ε·|coeff|/|R'(z)|); the closest pair
    # here is separated by ≥ 0.1, so 1e-12 is ≥ 100× the expected error.
    assert np.max(np.abs(theirs - ours)) < 1e-12
    # DC gain of the position estimate G_θ(1) = H (I − A)^{-1} K = 1 (SPEC §3, (55)). The solve
    # with I − A (whose smallest singular value ~ T²γ-scale) loses digits: 1e-9 is the CLI's
    # own reliability bound (DC_GAIN_TOL = 1e-6) tightened to what these s give.
    assert abs(float(np.real(control.dcgain(tf))) - t.dc_gain) < 1e-9


# ---------------------------------------------------------------- dynamics

Q = np.array([0.1, 0.7, -0.4, 0.3, 0.5, 0.6])
QD = np.array([0.3, -0.2, 0.5, 0.1, -0.4, 0.2])
QDD = np.array([0.5, 0.1, -0.3, 0.2, 0.4, -0.6])


@pytest.mark.parametrize("friction", [True, False])
def test_dynamics_equals_cli(bks_cli, friction):
    extra = [] if friction else ["--no-friction"]
    ref = bks_cli.json("dynamics", "--robot", "puma560", f"--q={LIST(Q)}", f"--qd={LIST(QD)}", f"--qdd={LIST(QDD)}", *extra)
    tau = bks.rnea("puma560", Q, QD, QDD, friction=friction)
    assert tau.tolist() == ref["tau"]
    assert bks.mass_matrix("puma560", Q).tolist() == ref["mass_matrix"]
    assert bks.gravity("puma560", Q).tolist() == ref["gravity"]
    fwd = bks_cli.json("dynamics", "--robot", "puma560", f"--q={LIST(Q)}", f"--qd={LIST(QD)}", f"--tau={LIST(tau)}", *extra)
    qdd = bks.forward_dynamics("puma560", Q, QD, tau, friction=friction)
    assert qdd.tolist() == fwd["qdd"]
    assert np.max(np.abs(qdd - QDD)) < 1e-12  # round trip through M⁻¹


def test_dynamics_batches_and_dtypes(root):
    qs = np.stack([Q, -Q, 0.5 * Q])
    taus = bks.rnea("puma560", qs, qs * 0.1, qs * 0.2)
    assert taus.shape == (3, 6)
    for i in range(3):
        assert taus[i].tolist() == bks.rnea("puma560", qs[i], qs[i] * 0.1, qs[i] * 0.2).tolist()
    assert bks.mass_matrix("puma560", qs).shape == (3, 6, 6)
    q32 = Q.astype(np.float32)
    assert bks.gravity("puma560", list(q32)).tolist() == bks.gravity("puma560", q32.astype(float)).tolist()
    # A TOML model file: the planar arm of SPEC §4, d11 = 1.5 + cos q2 (preset docs).
    toml = root / "controller" / "models" / "planar2.toml"
    if toml.exists():
        M = bks.mass_matrix(toml, [0.0, 0.3])
        assert abs(M[0, 0] - (1.5 + math.cos(0.3))) < 1e-14
    M = bks.mass_matrix("planar2", [0.0, 0.3])
    assert abs(M[0, 0] - (1.5 + math.cos(0.3))) < 1e-14 and abs(M[1, 1] - 0.25) < 1e-15
    with pytest.raises(ValueError, match="expected 1-D arrays"):
        bks.rnea("puma560", qs, Q, Q)


def test_dynamics_toml_model_equals_cli(bks_cli, tmp_path):
    model = tmp_path / "arm.toml"
    model.write_text(
        'name = "arm"\ngravity = [0.0, -9.8, 0.0]\nfriction = { viscous = false, coulomb = false }\n'
        + "".join(
            f"[[link]]\nd = 0.0\na = {a}\nalpha = 0.0\nmass = {m}\ncom = [{-a / 2}, 0.0, 0.0]\ninertia = [0.0, 0.0, {m * a * a / 12}]\n"
            for a, m in [(0.8, 2.0), (0.5, 1.0)]
        )
    )
    r = bks_cli.run("dynamics", "--robot", str(model), "--q=0.2,0.4", "--qd=0.1,0.0", "--qdd=0.0,0.3", "--json")
    if r.returncode != 0:
        pytest.fail(f"model file rejected by the CLI: {r.stderr}")
    ref = json.loads(r.stdout)
    assert bks.rnea(model, [0.2, 0.4], [0.1, 0.0], [0.0, 0.3]).tolist() == ref["tau"]


def test_puma560_matches_robotics_toolbox():
    rtb = pytest.importorskip("roboticstoolbox")  # installed by python/ci.sh
    # Our preset is the Toolbox's DH Puma560 (Corke & Armstrong-Hélouvry; controller preset docs):
    # standard DH, armature G²J_m, viscous B and Coulomb Tc referred through G. Only the joint
    # limits differ (ours ±160°, ±110°, …), which dynamics do not use. qd has no zero entry so
    # the Coulomb sign convention at q̇ = 0 does not enter.
    p = rtb.models.DH.Puma560()
    pn = p.nofriction(coulomb=True, viscous=True)
    rng = np.random.default_rng(19)
    for _ in range(5):
        q = rng.uniform(-2, 2, 6)
        qd = rng.uniform(0.1, 1.0, 6) * rng.choice([-1, 1], 6)
        qdd = rng.uniform(-2, 2, 6)
        for robot, fr in [(p, True), (pn, False)]:
            tau = bks.rnea("puma560", q, qd, qdd, friction=fr)
            assert np.max(np.abs(tau - robot.rne(q, qd, qdd))) < TOL_RTB_TAU
            assert np.max(np.abs(bks.forward_dynamics("puma560", q, qd, tau, friction=fr) - robot.accel(q, qd, tau))) < TOL_RTB_QDD
        assert np.max(np.abs(bks.mass_matrix("puma560", q) - p.inertia(q))) < TOL_RTB_M
        assert np.max(np.abs(bks.gravity("puma560", q) - p.gravload(q))) < TOL_RTB_TAU


# ---------------------------------------------------------------- simulation, loop, sweep, validate

def test_simulate_returns_recording_and_cli_metrics(bks_cli):
    sim = bks.simulate(2, "bks-smooth", duration=0.5)
    ref = bks_cli.json("simulate", "--case=2", "--controller=bks-smooth", "--duration=0.5")
    for key in ("case", "controller", "loop", "noise", "duration_s", "disturbance_window_s", "metrics"):
        assert sim.json[key] == ref[key], key
    n = 500  # 0.5 s at 1 kHz, record_every = 1: one sample per control step k, t = k·dt, k < 500
    assert sim.t.shape == (n,) and sim.q.shape == (n, 6) and sim.tau.shape == (n, 6)
    assert set(sim.signals) == {"q", "qd", "q_meas", "q_d", "qd_d", "qdd_d", "tau", "tau_d", "u", "d", "d_hat"}
    # the recording is the one the metrics were computed from: the max error is attained in it
    e = sim.q - sim.q_d
    assert np.max(np.abs(e), axis=0).tolist() == ref["metrics"]["max_error"]
    assert sim.t[0] == 0.0 and abs(sim.t[-1] - 0.499) < 1e-12
    assert np.all(np.isfinite(sim.d_hat))  # bks-smooth gives an estimate at every step


def test_simulate_releases_the_gil():
    ticks = []
    stop = threading.Event()

    def ticker():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    th = threading.Thread(target=ticker)
    th.start()
    # The call must last long enough to count ticks during it: on a fast VM a 2-s simulation
    # took 8.8 ms (2026-12-24), so the simulated duration doubles until the call lasts > 20 ms
    # (within the 200-s recording bound).
    duration = 2.0
    try:
        while True:
            t0 = time.perf_counter()
            bks.simulate(1, "raw", duration=duration)
            t1 = time.perf_counter()
            if (t1 - t0) * 1e3 > 20 or duration >= 128.0:
                break
            duration *= 2.0
    finally:
        stop.set()
        th.join()
    during = [t for t in ticks if t0 < t < t1]
    # The ticker wants one tick per ms. A native call that holds the GIL starves it: a
    # backtracking re.match (C code, GIL held) let it tick 4 times in 11.7 s here (0.0003 per
    # ms). With the GIL released it ticked 18 times in a 36-ms run at load 18 (0.5 per ms). The
    # bound, 0.1 per ms, sits between the two with a margin of 5x and 300x.
    ms = (t1 - t0) * 1e3
    assert ms > 20 and len(during) >= max(3, 0.1 * ms), (ms, len(during))


def test_loop_analysis_equals_cli(bks_cli):
    a = bks.loop_analysis("bks-smooth", loop="paper", s=0.55)
    ref = bks_cli.json("loop", "--loop=paper", "--controller=bks-smooth", "--s=0.55", "--dt=0.001")
    assert a.json == ref
    assert a.poles.dtype == np.complex128 and a.poles.shape == (ref["dim"],)
    assert [[p.real, p.imag] for p in a.poles] == ref["poles"]
    assert np.max(np.abs(a.poles)) == ref["spectral_radius"] and a.stable is True
    assert a.frequency_response.magnitude.shape == a.frequency_response.freq_hz.shape


def test_sweep_equals_cli(bks_cli, tmp_path, root):
    plan = tmp_path / "plan.toml"
    base = root / "validation" / "sweeps" / "small-base.toml"
    plan.write_text(
        f'[sweep]\nbase = "{base}"\ncontrollers = ["raw"]\nbaseline = "raw"\nseeds = 1\n\n[factors]\nduration = [0.2]\n'
    )
    r = bks.sweep(plan, tmp_path / "py")
    ref = bks_cli.json("sweep", str(plan), "--out", str(tmp_path / "cli"))
    timing = {"out", "wall_time_s", "cells_per_s"}
    assert {k: v for k, v in r.json.items() if k not in timing} == {k: v for k, v in ref.items() if k not in timing}
    assert r.cells_run == 1
    a = (tmp_path / "py" / "summary.json").read_bytes()
    b = (tmp_path / "cli" / "summary.json").read_bytes()
    assert a == b  # the sweep contract: same plan, same bytes


def test_validate_quick_writes_the_report(tmp_path):
    out = tmp_path / "report"
    r = bks.validate(out=out, quick=True, seeds=1)
    assert (out / "summary.json").exists() and (out / "index.html").exists()
    assert [c.id for c in r.claims] == [c["id"] for c in json.loads((out / "summary.json").read_text())["claims"]]


def test_cli_passthrough():
    assert bks.cli("tune", "--s", "0.55") == bks.tune(s=0.55).json


# ---------------------------------------------------------------- the notebook-style example

def test_example_runs(tmp_path, root, monkeypatch):
    import matplotlib

    matplotlib.use("Agg")
    monkeypatch.chdir(tmp_path)
    path = pathlib.Path(__file__).resolve().parents[1] / "examples" / "error_curve_and_closed_loop.py"
    ns = {"__name__": "__main__"}
    exec(compile(path.read_text(), str(path), "exec"), ns)
    for png in ("operator_error.png", "closed_loop.png"):
        assert (tmp_path / png).stat().st_size > 5000
