#!/usr/bin/env python3
"""The geometrically exact wing's steady state in SciPy, for comparison with the Rust solve.

Optional and not part of `make test`. Needs NumPy and SciPy:

    python3 -m pip install scipy        # (pulls in numpy)
    cargo build --release --bin piezowing
    python3 bench/scipy_exact.py                  # `paper`, 64 links, 41 Hz, 120 V: ~30 s
    python3 bench/scipy_exact.py --repeat 3       # best and median of three SciPy solves

The Rust benchmark `exact_steady_64_links_120v` (benches/core.rs) computes
`ExactWing::steady_state(120 V, 41 Hz)` of the `paper` configuration at its calibrated ζ with 64
links and the default `ExactSettings`: 10 plain periods from the straight wing at rest, then
Newton–Picard shooting on the period map (Newton in the first two linear modes, angle and rate,
Picard iteration elsewhere) to a weighted RMS correction below 1e-10 of the orbit's size, each
period integrated by fixed-step SDIRK4 (L-stable, order 4, 128 equal steps per period; the
stage equations by the O(M) articulated-body recursion), then one recorded cycle whose 128
tip samples give the first harmonic. This script computes the same steady state with SciPy:

1. The chain. The CLI prints no chain, so the script rebuilds it in NumPy exactly as
   `src/model/structure/exact/chain.rs` does, from the same TOML file the binary read (the
   `file` field of `piezowing structure --json`) and the variant's `stiffness` and
   `moment_arm` options (`src/model/structure/section.rs`): links per uniform segment, link
   masses, G_kl, the joint stiffnesses 1/∫ds/EI over the cells between centroids, the piezo
   weights and Γ. The damping ratio ζ (calibrated for `paper`) and the drive come from the
   JSON; α = 2ζ/ω₁ with ω₁ the chain's own first frequency, as in `response.rs`. Checked: the
   chain's first frequency against the stepped Euler–Bernoulli beam's of the JSON
   (`first_natural_frequency_hz`), at M links and, Richardson-extrapolated in M⁻², from M and
   2M links (for `paper` the first differs by the chain's O(M⁻²) error, −1.3e-4 at 64 links,
   the second by −3e-8: the masses, EI and cells are the Rust's), and in the end the steady
   state itself.
2. The equations. Lagrange's equations of `dynamics.rs` in absolute link angles θ,
   M(θ) θ̈ = Γ V cos Ωt (w_k − w_{k+1}) − Kθ − αKθ̇ − Σ_l G_kl sin(θ_k − θ_l) θ̇_l²,
   M_kl = G_kl cos(θ_k − θ_l), as a first-order system of 2M states for `solve_ivp`, the
   accelerations by a dense `numpy.linalg.solve` per evaluation (vectorised, so that the
   finite-difference Jacobian is one call).
3. The integrator: `solve_ivp(method="BDF")`. The chain is stiff (stiffness-proportional
   damping makes its upper modes overdamped, eigenvalues down to about −α ω_M² ≈ −1e9 s⁻¹ at
   64 links), so an explicit method (RK45, DOP853) would need ~1e5 steps per period; of
   SciPy's implicit methods BDF was the fastest at this tolerance on this problem (over the
   first three periods from rest: Radau 2.2 times and LSODA 1.8 times its time; `--method`
   changes it). SciPy has no fixed-step implicit integrator, so the tolerance is the one the
   Rust uses for its adaptive integrations, `[integration]` of the same TOML file (as
   `scipy_dop853.py` does): rtol = relative_tolerance (1e-9), atol = absolute_tolerance
   (1e-12) in the states' natural units (rad for θ, rad · Ω for θ̇, the rate scaling of the
   shooting's weights). The Rust's fixed 128 steps are a different control (`ExactSettings`:
   the amplitude within 1e-6 of 512 steps); the relative difference printed below, 1e-7, is
   that error: `--rtol 1e-10` moves SciPy's answer by 4e-11 (and costs about the same, 43
   periods instead of 54), while `--rtol 1e-8` is too coarse for the shooting (the period
   map's noise exceeds its 1e-10: 745 periods, ten times the time).
4. The steady state: the same 10 warm-up periods from rest (one `solve_ivp` call), then
   `scipy.optimize.newton_krylov` on F(z) = w∘P(z/w) − z (P the period map, one `solve_ivp`
   call per period; w the Rust's shooting weights, 1 for θ, 1/Ω for θ̇), stopped when the
   weighted RMS of F is below `--tolerance` (the Rust's 1e-10) of the warm-up state's.
   Newton–Krylov is what SciPy offers for a large fixed-point problem: Jacobian-free (each
   GMRES iteration is one period map, its directional derivative by a forward difference with
   `rdiff` = the Rust's difference step 1e-6), and since the period map's Jacobian is the
   identity plus a few slow modes, GMRES finds them itself — the subspace the Rust's
   Newton–Picard is given. A dense
   finite-difference Jacobian (`scipy.optimize.root` with hybr/lm) would cost 2M = 128 period
   maps per Jacobian; plain iteration from rest would need a few hundred periods at ζ ≈ 0.04.
   The residual test replaces the Rust's test on the correction (with the first mode's linear
   multiplier ρ₁ = exp(−ζω₁T) ≈ 0.78 the correction is at most about 1/(1 − ρ₁) ≈ 5 times the
   residual). On the `paper` wing at 120 V: 6 Newton iterations, 43 period maps.
5. The answer: one more period with `t_eval` at the 128 step times of the Rust's recorded
   cycle, the tip y = Σ hᵢ sin θᵢ there, its first harmonic (periodic trapezoid rule, as
   `periodic_orbit::first_harmonic`) and the largest chord angle, against the Rust's
   `tip_amplitude_m` and `flapping_angle_chord_deg` of
   `piezowing structure --variant paper --model exact:64 --voltage 120 --json`.

Timing: the SciPy solve (steps 4 and 5, the chain built beforehand; the Rust's `steady_state`
also starts from a built wing) with `time.perf_counter`, best and median of `--repeat` runs.
The Rust rows: criterion's mean for `exact_steady_64_links_120v`
(`target/criterion/exact_steady_64_links_120v/new/estimates.json`, if `cargo bench --bench core`
has run), and the whole command above, median of `--rust-runs` runs, wall time, process start
included, nothing subtracted: it also resolves the configuration (the cubic model's damping
calibration), answers the single mode at 120 V, and checks the exact wing's convergence in links
(16, 32 and again 64 links at 120 V), so it is an upper bound of the Rust steady state, more
than twice its cost. BLAS threads are set to 1 before NumPy loads (unless set already): the
Rust solve is single-threaded, and on the small matrices here more threads only add contention.
"""

import argparse
import json
import math
import os
import pathlib
import statistics
import subprocess
import sys
import time
import tomllib

for _variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_variable, "1")

CRATE_ROOT = pathlib.Path(__file__).resolve().parent.parent
RUST_BENCHMARK = "exact_steady_64_links_120v"
# ExactSettings::default() and SteadyStateSettings/ShootingSettings::default() of the Rust.
WARMUP_CYCLES = 10
SHOOTING_TOLERANCE = 1e-10
DIFFERENCE_STEP = 1e-6
STEPS_PER_PERIOD = 128

try:
    import numpy as np
    from scipy import __version__ as scipy_version
    from scipy.integrate import solve_ivp
    from scipy.linalg import eigh
    from scipy.optimize import newton_krylov
except ImportError:
    sys.exit(
        "scipy_exact.py needs NumPy and SciPy: `python3 -m pip install scipy` "
        "(this comparison is optional and not part of `make test`)"
    )


# --- the Rust's inputs -----------------------------------------------------------------------


def binary_command() -> list:
    binary = CRATE_ROOT / "target" / "release" / "piezowing"
    if binary.exists():
        return [str(binary)]
    return ["cargo", "run", "--quiet", "--release", "--bin", "piezowing", "--"]


def rust_command(args) -> list:
    cmd = binary_command() + ["structure", "--variant", args.variant]
    if args.config:
        cmd += ["--config", str(args.config)]
    return cmd + ["--model", f"exact:{args.links}", "--voltage", f"{args.voltage:g}", "--json"]


def run_json(cmd: list) -> dict:
    out = subprocess.run(cmd, cwd=CRATE_ROOT, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({out.returncode}):\n{out.stderr}{out.stdout[-2000:]}")
    return json.loads(out.stdout)


# --- the chain, as src/model/structure/section.rs and exact/chain.rs build it -----------------


def section_model(config: dict, options: dict) -> dict:
    """The uniform segments (start, end, mass per length, EI), l, l1, l2 and Γ (section.rs)."""
    structure = config["structure"]
    sub = {k: v["value"] for k, v in structure["substrate"].items() if isinstance(v, dict)}
    pz = {
        k: v["value"]
        for k, v in structure["piezo"].items()
        if isinstance(v, dict) and "value" in v
    }
    actuation = structure["piezo"]["actuation"]
    if actuation["kind"] != "d31":
        sys.exit(f"scipy_exact.py rebuilds d31 actuation only, not {actuation['kind']!r}")
    e31 = pz["youngs_modulus"] * actuation["d31"]["value"]  # Actuation::stress_coefficient
    axial_p = pz["youngs_modulus"] * pz["width"] * pz["thickness"]
    axial_b = sub["youngs_modulus"] * sub["width"] * sub["thickness"]
    y_n = axial_p * (pz["thickness"] + sub["thickness"]) / (2.0 * (axial_p + axial_b))  # Eq. (4)
    ei_bare = sub["youngs_modulus"] * sub["width"] * sub["thickness"] ** 3 / 12.0
    centre = 0.5 * (sub["thickness"] + pz["thickness"])
    ei_composite = sub["youngs_modulus"] * sub["width"] * (
        sub["thickness"] ** 3 / 12.0 + sub["thickness"] * y_n * y_n
    ) + pz["youngs_modulus"] * pz["width"] * (
        pz["thickness"] ** 3 / 12.0 + pz["thickness"] * (centre - y_n) ** 2
    )
    stiffness = {"substrate_only": ei_bare, "composite": ei_composite}[options["stiffness"]]
    arms = {"composite_neutral_axis": centre - y_n, "substrate_midplane": centre}
    arm = arms[options["moment_arm"]]
    m_bare = sub["density"] * sub["width"] * sub["thickness"]  # Eq. (6)
    m_covered = m_bare + pz["density"] * pz["width"] * pz["thickness"]
    length = sub["length"]
    l1, l2 = pz["start"], min(pz["start"] + pz["length"], length)
    segments = [
        (a, b, m_covered if covered else m_bare, stiffness if covered else ei_bare)
        for a, b, covered in ((0.0, l1, False), (l1, l2, True), (l2, length, False))
        if b - a > 1e-12 * length
    ]
    return {
        "segments": segments,
        "length": length,
        "patch": (l1, l2),
        "gamma": e31 * pz["width"] * arm,
    }


def compliance(sections: dict, a: float, b: float, lo: float, hi: float) -> float:
    """∫ ds/EI over [a, b] ∩ [lo, hi] on the piecewise-uniform beam."""
    total = 0.0
    for start, end, _, ei in sections["segments"]:
        x0, x1 = max(a, start, lo), min(b, end, hi)
        if x1 > x0:
            total += (x1 - x0) / ei
    return total


def link_chain(sections: dict, links: int) -> dict:
    """LinkChain::build: links per segment, masses, G, joint stiffnesses, piezo torques."""
    length = sections["length"]
    nodes, mass = [0.0], []
    for start, end, per_length, _ in sections["segments"]:
        span = end - start
        count = max(1, math.floor(links * span / length + 0.5))  # f64::round for x > 0
        for i in range(1, count + 1):
            node = end if i == count else start + span * i / count
            mass.append(per_length * (node - nodes[-1]))
            nodes.append(node)
    nodes, mass = np.array(nodes), np.array(mass)
    m = len(mass)
    h = np.diff(nodes)
    d = 0.5 * h
    rotary = mass * h * h / 12.0
    k, w = np.empty(m), np.empty(m)
    for j in range(m):
        a = 0.0 if j == 0 else nodes[j - 1] + d[j - 1]
        b = nodes[j] + d[j]
        total = compliance(sections, a, b, -math.inf, math.inf)
        k[j] = 1.0 / total
        w[j] = compliance(sections, a, b, *sections["patch"]) / total
    tail = np.concatenate([np.cumsum(mass[::-1])[::-1][1:], [0.0]])  # Σ_{i>k} m_i
    diagonal = mass * d * d + rotary + h * h * tail
    u = mass * d + h * tail
    index = np.arange(m)
    g = np.where(
        index[:, None] < index[None, :], h[:, None] * u[None, :], h[None, :] * u[:, None]
    )
    g[index, index] = diagonal
    k_next = np.append(k[1:], 0.0)
    stiffness = np.diag(k + k_next) - np.diag(k[1:], 1) - np.diag(k[1:], -1)
    return {
        "h": h,
        "G": g,
        "K": stiffness,
        "k": k,
        "k_next": k_next,
        "torque": sections["gamma"] * (w - np.append(w[1:], 0.0)),
    }


def first_frequency_hz(chain: dict) -> float:
    return math.sqrt(eigh(chain["K"], chain["G"], eigvals_only=True, subset_by_index=[0, 0])[0]) / (
        2.0 * math.pi
    )


# --- the forced chain, as exact/dynamics.rs writes it ----------------------------------------


def chain_rhs(chain: dict, alpha: float, voltage: float, drive: float):
    """d/dt (θ, θ̇) of M(θ) θ̈ = Γ V cos Ωt (w_k − w_{k+1}) − Kθ − αKθ̇
    − Σ_l G_kl sin(θ_k − θ_l) θ̇_l²; y of shape (2M,) or (2M, n) (vectorised: a state a column)."""
    g, k, k_next, torque = chain["G"], chain["k"], chain["k_next"], chain["torque"]
    m = len(k)

    def springs(x):  # K x, x₋₁ = 0 at the clamp, no spring beyond the tip
        below = np.zeros_like(x)
        below[1:] = x[:-1]
        above = np.zeros_like(x)
        above[:-1] = x[1:]
        if x.ndim == 2:
            return k[:, None] * (x - below) - k_next[:, None] * (above - x)
        return k * (x - below) - k_next * (above - x)

    def rhs(t, y):
        theta, rate = y[:m], y[m:]
        c, s = np.cos(theta), np.sin(theta)
        squared = rate * rate
        centripetal = s * (g @ (c * squared)) - c * (g @ (s * squared))
        drive_torque = voltage * math.cos(drive * t) * torque
        if y.ndim == 2:
            drive_torque = drive_torque[:, None]
        force = drive_torque - springs(theta) - alpha * springs(rate) - centripetal
        if y.ndim == 1:
            mass = g * (np.outer(c, c) + np.outer(s, s))
            return np.concatenate([rate, np.linalg.solve(mass, force)])
        mass = g[None] * (c.T[:, :, None] * c.T[:, None, :] + s.T[:, :, None] * s.T[:, None, :])
        acceleration = np.linalg.solve(mass, force.T[:, :, None])[:, :, 0].T
        return np.concatenate([rate, acceleration])

    return rhs


def first_harmonic(x: np.ndarray) -> float:
    n = len(x)
    phase = 2.0 * math.pi * np.arange(n) / n
    return 2.0 * math.hypot(float(x @ np.cos(phase)), float(x @ np.sin(phase))) / n


def rms(x: np.ndarray) -> float:
    return math.sqrt(float(np.mean(x * x)))


def scipy_steady_state(chain, rhs, drive, args, rtol, atol):
    """Warm-up from rest, Newton–Krylov shooting, one recorded cycle; returns the measures."""
    m = len(chain["k"])
    period = 2.0 * math.pi / drive
    weights = np.concatenate([np.ones(m), np.full(m, 1.0 / drive)])
    counts = {"periods": 0, "nfev": 0, "iterations": 0}

    def integrate(y, cycles, t_eval=None):
        sol = solve_ivp(
            rhs,
            (0.0, cycles * period),
            y,
            method=args.method,
            rtol=rtol,
            atol=atol,
            vectorized=True,
            t_eval=t_eval,
        )
        if not sol.success:
            sys.exit(f"solve_ivp {args.method} failed: {sol.message}")
        counts["periods"] += cycles
        counts["nfev"] += sol.nfev
        return sol

    warm = integrate(np.zeros(2 * m), args.warmup).y[:, -1]
    z0 = weights * warm
    f_tol = args.tolerance * rms(z0)

    def residual(z):
        f = weights * integrate(z / weights, 1).y[:, -1] - z
        if args.verbose:
            relative = rms(f) / rms(z)
            print(f"  period map {counts['periods']}: |F|/|z| = {relative:.3e}", file=sys.stderr)
        return f

    def iteration(z, f):
        counts["iterations"] += 1
        if args.verbose:
            relative = rms(f) / rms(z)
            n = counts["iterations"]
            print(f"Newton iteration {n}: |F|/|z| = {relative:.3e}", file=sys.stderr)

    z = newton_krylov(
        residual,
        z0,
        rdiff=DIFFERENCE_STEP,
        f_tol=f_tol,
        tol_norm=rms,
        method="lgmres",
        callback=iteration,
    )
    orbit = z / weights
    recorded = integrate(orbit, 1, t_eval=period * np.arange(STEPS_PER_PERIOD) / STEPS_PER_PERIOD)
    theta = recorded.y[:m]
    h = chain["h"][:, None]
    tip_x, tip_y = (h * np.cos(theta)).sum(0), (h * np.sin(theta)).sum(0)
    return {
        "tip_m": first_harmonic(tip_y),
        "chord_deg": math.degrees(float(np.max(np.abs(np.arctan2(tip_y, tip_x))))),
        "periods": counts["periods"],
        "nfev": counts["nfev"],
        "iterations": counts["iterations"],
    }


def rust_whole_command(cmd, runs):
    """Wall times (s) of `runs` runs of the whole command."""
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        out = subprocess.run(cmd, cwd=CRATE_ROOT, capture_output=True)
        times.append(time.perf_counter() - start)
        if out.returncode != 0:
            sys.exit(f"{' '.join(cmd)} failed ({out.returncode})")
    return times


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", help="output of the Rust command (default: run it)")
    parser.add_argument("--config", help="parameter file passed to the binary (default: its own)")
    parser.add_argument("--variant", default="paper")
    parser.add_argument("--voltage", type=float, default=120.0, help="voltage amplitude (V)")
    parser.add_argument("--links", type=int, default=64, help="links of the chain")
    parser.add_argument("--method", default="BDF", help="solve_ivp method (an implicit one)")
    parser.add_argument("--rtol", type=float, help="default: relative_tolerance of the TOML")
    parser.add_argument(
        "--tolerance",
        type=float,
        default=SHOOTING_TOLERANCE,
        help="shooting: weighted RMS residual over the state's (default: the Rust's 1e-10)",
    )
    parser.add_argument("--warmup", type=int, default=WARMUP_CYCLES, help="plain periods first")
    parser.add_argument("--repeat", type=int, default=1, help="timed SciPy solves (~30 s each)")
    parser.add_argument("--rust-runs", type=int, default=5, help="timed runs of the Rust command")
    parser.add_argument("--verbose", action="store_true", help="the shooting's residuals on stderr")
    args = parser.parse_args()

    cmd = rust_command(args)
    data = json.loads(pathlib.Path(args.json).read_text()) if args.json else run_json(cmd)
    if "error" in data:
        sys.exit(f"the Rust answer is an error: {data['error']}")
    config = tomllib.loads(pathlib.Path(data["file"]).read_text())
    integration = config["integration"]
    model = data["model"]
    rust = next(r for r in data["model_form"]["results"] if r["voltage_v"] == args.voltage)
    zeta = model["damping_ratio"]
    drive = 2.0 * math.pi * model["drive_frequency_hz"]

    sections = section_model(config, data["options"])
    chain = link_chain(sections, args.links)
    m = len(chain["k"])
    f1 = first_frequency_hz(chain)
    f1_fine = first_frequency_hz(link_chain(sections, 2 * args.links))
    f1_limit = (4.0 * f1_fine - f1) / 3.0
    f1_beam = model["first_natural_frequency_hz"]
    print(
        f"chain of {m} links rebuilt from {data['file']} ({args.variant}): first frequency "
        f"{f1:.6f} Hz ({f1 / f1_beam - 1:+.1e} from the stepped beam's {f1_beam:.6f} Hz of the "
        f"JSON), Richardson limit from {m} and {2 * m} links {f1_limit:.6f} Hz "
        f"({f1_limit / f1_beam - 1:+.1e})",
        file=sys.stderr,
    )
    alpha = 2.0 * zeta / (2.0 * math.pi * f1)
    rhs = chain_rhs(chain, alpha, args.voltage, drive)
    rtol = args.rtol if args.rtol else integration["relative_tolerance"]
    atol_angle = integration["absolute_tolerance"]
    atol = np.concatenate([np.full(m, atol_angle), np.full(m, atol_angle * drive)])

    times, answer = [], None
    for _ in range(args.repeat):
        start = time.perf_counter()
        answer = scipy_steady_state(chain, rhs, drive, args, rtol, atol)
        times.append(time.perf_counter() - start)
    best, median = min(times), statistics.median(times)
    difference = answer["tip_m"] / rust["tip_amplitude_m"] - 1.0
    print(
        f"SciPy {scipy_version} solve_ivp {args.method}, rtol {rtol:g}, atol {atol_angle:g} rad "
        f"(θ) / {atol[-1]:g} rad/s (θ̇); newton_krylov to {args.tolerance:g}: "
        f"{answer['iterations']} Newton iterations, {answer['periods']} periods integrated "
        f"({args.warmup} warm-up, 1 recorded), {answer['nfev']} rhs evaluations; "
        f"{args.variant} ζ = {zeta:.6g}, {model['drive_frequency_hz']:g} Hz, {args.voltage:g} V",
        file=sys.stderr,
    )
    print(
        f"tip first harmonic: SciPy {answer['tip_m']:.9e} m, Rust (JSON) "
        f"{rust['tip_amplitude_m']:.9e} m, relative difference {difference:.2e}; largest chord "
        f"angle SciPy {answer['chord_deg']:.6f}°, Rust {rust['flapping_angle_chord_deg']:.6f}°",
        file=sys.stderr,
    )

    # (label, seconds, note); the criterion row only where the benchmark computes the same.
    rust_rows = []
    estimates = CRATE_ROOT / "target" / "criterion" / RUST_BENCHMARK / "new" / "estimates.json"
    benchmarked = (args.variant, args.links, args.voltage, args.config) == (
        "paper",
        64,
        120.0,
        None,
    )
    if benchmarked and estimates.exists():
        mean_s = json.loads(estimates.read_text())["mean"]["point_estimate"] * 1e-9
        rust_rows.append(
            (
                f"Rust `ExactWing::steady_state` (SDIRK4, 128 steps/period, Newton–Picard), "
                f"criterion mean of `{RUST_BENCHMARK}`",
                mean_s,
                "",
            )
        )
    elif benchmarked:
        print(f"{estimates} not found (run `cargo bench --bench core`)", file=sys.stderr)
    if args.rust_runs > 0:
        whole = rust_whole_command(cmd, args.rust_runs)
        # beyond::exact_convergence: links/4, links/2, links (at least 4 each).
        ladder = sorted({max(args.links // 4, 4), max(args.links // 2, 4), max(args.links, 4)})
        ladder = ", ".join(str(n) for n in ladder)
        rust_rows.append(
            (
                f"Rust, the whole command `piezowing structure --variant {args.variant} --model "
                f"exact:{args.links} --voltage {args.voltage:g} --json` (with its convergence "
                f"in links: {ladder}), wall time, median of {args.rust_runs}",
                statistics.median(whole),
                f" (best {min(whole) * 1e3:.0f} ms)",
            )
        )
    reference = min((t for _, t, _ in rust_rows), default=None)

    def ratio(seconds):
        if reference is None:
            return "–"
        r = seconds / reference
        return f"{r:.1f}" if r < 10 else f"{r:.0f}"

    print(
        f"| solver ({args.variant}, {m} links, {model['drive_frequency_hz']:g} Hz, "
        f"{args.voltage:g} V) | tip first harmonic | time | ratio |"
    )
    print("|---|---:|---:|---:|")
    print(
        f"| SciPy {scipy_version} `solve_ivp` {args.method} (rtol {rtol:g}) + `newton_krylov`, "
        f"{answer['periods']} periods, best / median of {args.repeat} | "
        f"{answer['tip_m'] * 1e3:.6f} mm | {best:.2f} / {median:.2f} s | {ratio(best)} |"
    )
    for label, seconds, note in rust_rows:
        print(
            f"| {label} | {rust['tip_amplitude_m'] * 1e3:.6f} mm | "
            f"{seconds * 1e3:.1f} ms{note} | {ratio(seconds)} |"
        )
    print(
        f"\nThe tip amplitudes differ by {difference:.1e} (relative): the Rust's fixed 128 steps "
        f"per period. Ratio: time over the fastest Rust row's."
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
