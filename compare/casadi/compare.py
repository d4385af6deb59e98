"""The paper's motion problem in CasADi + IPOPT, against door-opt, at the same
bases, with the same spline space, the same quadrature and the same tolerance
(issue 23, "a peer to measure against"). A comparison, not a test: CI never
runs it.

    pip install casadi ./python        # once, into the environment that runs it
    python compare/casadi/compare.py   # from the repository's root

For each base it solves min over Φ of J(Φ) = Σ_q w_q (τ1² + τ2²)(t_q):

- φ(t): n quintic pieces joined C² with φ(0) = 0, φ̇(0) = 0, φ(T) = φ_T,
  φ̇(T) = 0, parameterised by Φ = (φ_1..φ_{n−1}, e_i, f_i) of (17), the map
  built as src/motion/spline.rs builds it (piece-local s, e and f scaled by
  h⁴, h⁵); the unknowns are Φ̂, the scaled Φ, as door-opt's are.
- τ = k [g1, g2] with k = gᵀK / (g1² + g2²), K = [M(θ)θ̈ + h(θ, θ̇); I_hinge φ̈],
  g = the cross product of the rows of Eᵀ = [J, ∂Ψ/∂φ], θ by the inverse
  kinematics on the branch θ2 ≥ 0 (README "The model, in short").
- The rule: Gauss–Legendre per spline piece, graded geometrically towards an
  end whose reach margin is below 0.05, with the node counts of
  QuadOptions::default() (src/motion/quadrature.rs) from the base's margins
  (door_opt's Model.reach, the same numbers src/base/mod.rs uses); the script
  checks that its node count equals the one door-opt reports (cost_check.nodes).
- Per-sample SX with common-subexpression elimination, `map` over the nodes,
  the whole NLP (with IPOPT's exact Hessian of the Lagrangian) generated as C
  and compiled with gcc -O2 (CasADi's jit through the shell compiler), IPOPT
  from the cubic start (e_i = f_i = 0, knots on the single cubic), as ours.
- The tolerance: door-opt stops at ‖∇(J/J₀)‖ < 1e−9 in its coordinates; IPOPT
  gets the objective J/J₀ and tol = 1e−9 with its own scaling off (its tol is
  then the max-norm of that gradient in Φ̂).

It prints J from CasADi and from `door-opt optimize --base=X,Y --json` at each
base and fails (exit 1) when they differ by more than 1e−8 relative; then the
time per solve of each, measured in this run: door-opt's library call
(door_opt's Model.optimize, the CLI's whole solve with its checks, in this
process) and IPOPT's solve of the compiled problem (compilation excluded and
reported apart), each the median of --repeat solves on one thread
(RAYON_NUM_THREADS=1 unless set).
"""

import argparse
import json
import os
import pathlib
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

import casadi as ca
import numpy as np

# One thread on both sides (CasADi's map and IPOPT run serially here).
os.environ.setdefault("RAYON_NUM_THREADS", "1")
import door_opt  # noqa: E402  (after the thread count)

ROOT = pathlib.Path(__file__).resolve().parents[2]
BASES = [(-0.911, -0.911), (-0.6, -0.7), (-0.3, -0.8)]

# QuadOptions::default() (src/motion/quadrature.rs).
NODES_PER_SEGMENT = 16
NEAR_NODES_PER_SEGMENT = 12
GRADED_NODES = 12
RATIO = 0.3
GRADE_BELOW = 0.05
INNER_FACTOR = 0.03
INTERIOR_FACTOR = 3.0
MAX_NODES_PER_SEGMENT = 160


def grading(margin):
    """(levels, ratio, nodes) for one end, or None (QuadOptions::grading)."""
    if margin >= GRADE_BELOW:
        return None
    inner = min(INNER_FACTOR * np.sqrt(max(margin, 1e-16)), 0.5)
    levels = int(max(np.ceil(np.log(inner) / np.log(RATIO)), 1.0))
    return levels, RATIO, GRADED_NODES


def graded_parts(a, b, g, towards_b):
    levels, q, k = g
    fr = [0.0] + [q ** j for j in range(levels, -1, -1)]
    length = b - a
    parts = []
    for u, v in zip(fr[:-1], fr[1:]):
        parts.append((b - v * length, b - u * length, k) if towards_b else (a + u * length, a + v * length, k))
    return parts[::-1] if towards_b else parts


def rule(duration, segments, margins, interior):
    """Nodes and weights on [0, T] (QuadOptions::rule, Rule::graded)."""
    g0, g1 = grading(margins[0]), grading(margins[1])
    if g0 is None and g1 is None and np.ceil(INTERIOR_FACTOR / max(interior, 1e-300)) <= NODES_PER_SEGMENT:
        # QuadOptions::is_regular: the shared uniform rule (the interior
        # margin alone decides; ungraded end margins count only below).
        return gauss_rule([(i * duration / segments, (i + 1) * duration / segments, NODES_PER_SEGMENT)
                           for i in range(segments)])
    m = NEAR_NODES_PER_SEGMENT if (g0 or g1) else NODES_PER_SEGMENT
    worst = interior
    for g, me in [(g0, margins[0]), (g1, margins[1])]:
        if g is None:
            worst = min(worst, me)
    need = int(np.ceil(INTERIOR_FACTOR / max(worst, 1e-300)))
    if need > MAX_NODES_PER_SEGMENT:
        raise SystemExit("the base needs more nodes than door-opt allows (unresolved)")
    m = max(m, need)
    n, h = segments, duration / segments
    parts = []
    for i in range(n):
        a, b = i * h, (i + 1) * h
        s0 = g0 if i == 0 else None
        s1 = g1 if i == n - 1 else None
        if s0 is None and s1 is None:
            parts.append((a, b, m))
            continue
        mid = 0.5 * (a + b) if (s0 and s1) else (b if s0 else a)
        if s0:
            parts += graded_parts(a, mid, s0, False)
        if s1:
            parts += graded_parts(mid, b, s1, True)
    return gauss_rule(parts)


def gauss_rule(parts):
    """Nodes and weights of a GL rule of k nodes on each (a, b, k) (Rule::from_parts)."""
    t, w = [], []
    for a, b, k in parts:
        x, wx = np.polynomial.legendre.leggauss(k)
        t += list(0.5 * (a + b) + 0.5 * (b - a) * x)
        w += list(0.5 * (b - a) * wx)
    return np.array(t), np.array(w)


def spline_map(n, duration, final_angle):
    """The affine map Φ̂ → piece coefficients (SplineMap::new): lin (6n × 3n−1), offset (6n)."""
    np_, nu = 3 * n - 1, 3 * n
    m = np.zeros((nu, nu))
    r = np.zeros((nu, np_ + 1))
    knot = lambda j: j - 1 if 1 <= j < n else None
    e_col = lambda i: n - 1 + 2 * i
    row = 0
    for i in range(n):
        b, c, d = 3 * i, 3 * i + 1, 3 * i + 2
        m[row, [b, c, d]] = 1.0
        if knot(i) is not None:
            r[row, knot(i)] -= 1.0
        if knot(i + 1) is not None:
            r[row, knot(i + 1)] += 1.0
        else:
            r[row, np_] += final_angle
        r[row, e_col(i)] -= 1.0
        r[row, e_col(i) + 1] -= 1.0
        row += 1
        m[row, b], m[row, c], m[row, d] = 1.0, 2.0, 3.0
        if i + 1 < n:
            m[row, 3 * (i + 1)] = -1.0
        r[row, e_col(i)] -= 4.0
        r[row, e_col(i) + 1] -= 5.0
        row += 1
        if i + 1 < n:
            m[row, c], m[row, d] = 2.0, 6.0
            m[row, 3 * (i + 1) + 1] = -2.0
            r[row, e_col(i)] -= 12.0
            r[row, e_col(i) + 1] -= 20.0
            row += 1
    m[row, 0] = 1.0
    x = np.linalg.solve(m, r)
    lin = np.zeros((6 * n, np_))
    offset = np.zeros(6 * n)
    for i in range(n):
        base = 6 * i
        if knot(i) is not None:
            lin[base, knot(i)] = 1.0
        for slot, u in [(1, 3 * i), (2, 3 * i + 1), (3, 3 * i + 2)]:
            lin[base + slot] = x[u, :np_]
            offset[base + slot] = x[u, np_]
        lin[base + 4, e_col(i)] = 1.0
        lin[base + 5, e_col(i) + 1] = 1.0
    return lin, offset


def node_states(lin, offset, n, duration, t):
    """(φ, φ̇, φ̈) at the nodes as A Φ̂ + b: three (N × 3n−1) matrices and offsets."""
    h = duration / n
    out = []
    for der in range(3):
        a = np.zeros((len(t), lin.shape[1]))
        b = np.zeros(len(t))
        for q, tq in enumerate(t):
            i = min(int(tq / h), n - 1)
            s = tq / h - i
            for k in range(der, 6):
                fac = np.prod(range(k - der + 1, k + 1)) if der else 1.0
                coef = fac * s ** (k - der) / h ** der
                a[q] += coef * lin[6 * i + k]
                b[q] += coef * offset[6 * i + k]
        out.append((a, b))
    return out


def sample_cost(p):
    """τ1² + τ2² at one state (φ, φ̇, φ̈) for base (x_b, y_b): an SX function with CSE."""
    arm, door = p["arm"], p["door"]
    l1, l2, m1, m2 = arm["l1"], arm["l2"], arm["m1"], arm["m2"]
    c1, c2, i1, i2 = arm["c1"], arm["c2"], arm["i1"], arm["i2"]
    l3 = door["l3"]
    hinge = door["inertia"] + door["mass"] * door["com"] ** 2
    phi, phid, phidd, xb, yb = (ca.SX.sym(n) for n in ["phi", "phi_d", "phi_dd", "x_b", "y_b"])
    # The knob and its φ-derivatives; its position relative to the base.
    pe = ca.vertcat(-l3 * ca.cos(phi), -l3 * ca.sin(phi))
    dpe = ca.vertcat(l3 * ca.sin(phi), -l3 * ca.cos(phi))
    ddpe = ca.vertcat(l3 * ca.cos(phi), l3 * ca.sin(phi))
    d = pe - ca.vertcat(xb, yb)
    # Inverse kinematics, θ2 ≥ 0.
    c = (ca.dot(d, d) - l1 ** 2 - l2 ** 2) / (2 * l1 * l2)
    th2 = ca.acos(c)
    th1 = ca.atan2(d[1], d[0]) - ca.atan2(l2 * ca.sin(th2), l1 + l2 * ca.cos(th2))
    s1, k1 = ca.sin(th1), ca.cos(th1)
    s12, k12 = ca.sin(th1 + th2), ca.cos(th1 + th2)
    jac = ca.vertcat(ca.horzcat(-l1 * s1 - l2 * s12, -l2 * s12), ca.horzcat(l1 * k1 + l2 * k12, l2 * k12))
    # θ̇ = J⁻¹ ṗ_e, θ̈ = J⁻¹ (p̈_e − J̇ θ̇).
    ped, pedd = dpe * phid, dpe * phidd + ddpe * phid ** 2
    thd = ca.solve(jac, ped)
    w1, w12 = thd[0], thd[0] + thd[1]
    jdot_thd = ca.vertcat(-l1 * k1 * w1 ** 2 - l2 * k12 * w12 ** 2, -l1 * s1 * w1 ** 2 - l2 * s12 * w12 ** 2)
    thdd = ca.solve(jac, pedd - jdot_thd)
    # M(θ)θ̈ + h(θ, θ̇), no gravity.
    cc2, sc2 = ca.cos(th2), ca.sin(th2)
    m11 = i1 + i2 + m1 * c1 ** 2 + m2 * (l1 ** 2 + c2 ** 2 + 2 * l1 * c2 * cc2)
    m12 = i2 + m2 * (c2 ** 2 + l1 * c2 * cc2)
    m22 = i2 + m2 * c2 ** 2
    hh = m2 * l1 * c2 * sc2
    k_1 = m11 * thdd[0] + m12 * thdd[1] - hh * (2 * thd[0] * thd[1] + thd[1] ** 2)
    k_2 = m12 * thdd[0] + m22 * thdd[1] + hh * thd[0] ** 2
    k_3 = hinge * phidd
    # g = the cross product of the rows of Eᵀ = [J, −∂p_e/∂φ].
    r1 = ca.vertcat(jac[0, 0], jac[0, 1], -dpe[0])
    r2 = ca.vertcat(jac[1, 0], jac[1, 1], -dpe[1])
    g = ca.cross(r1, r2)
    k = (g[0] * k_1 + g[1] * k_2 + g[2] * k_3) / (g[0] ** 2 + g[1] ** 2)
    tau_sq = k ** 2 * (g[0] ** 2 + g[1] ** 2)
    return ca.Function("sample_cost", [phi, phid, phidd, xb, yb], [tau_sq], {"cse": True})


class CasadiSolve:
    """The compiled NLP for one rule (one base's nodes)."""

    def __init__(self, params, t, w, build_dir):
        task = params["task"]
        n, duration, final = task["segments"], task["duration"], task["final_angle"]
        lin, offset = spline_map(n, duration, final)
        (a0, b0), (a1, b1), (a2, b2) = node_states(lin, offset, n, duration, t)
        f = sample_cost(params).map(len(t))
        x = ca.MX.sym("phi_hat", lin.shape[1])
        p = ca.MX.sym("p", 3)  # x_b, y_b, 1/J0
        rows = [(ca.DM(a) @ x + ca.DM(b)).T for a, b in [(a0, b0), (a1, b1), (a2, b2)]]
        ones = ca.DM.ones(1, len(t))
        cost = f(rows[0], rows[1], rows[2], p[0] * ones, p[1] * ones) @ ca.DM(w)
        self.cost = ca.Function("J", [x, p], [cost])
        opts = {
            "ipopt": {"tol": 1e-9, "nlp_scaling_method": "none", "print_level": 0, "sb": "yes",
                      "max_iter": 500, "hessian_approximation": "exact"},
            "print_time": False,
            "jit": True,
            "jit_name": "door_nlp",
            "compiler": "shell",
            "jit_options": {"compiler": "gcc", "flags": ["-O2"], "verbose": False, "directory": build_dir},
        }
        start = time.perf_counter()
        self.solver = ca.nlpsol("solver", "ipopt", {"x": x, "p": p, "f": cost * p[2]}, opts)
        self.compile_s = time.perf_counter() - start
        # The single cubic: knots on it, e = f = 0.
        tk = np.arange(1, n) * duration / n
        self.x0 = np.concatenate([final * (3 * (tk / duration) ** 2 - 2 * (tk / duration) ** 3),
                                  np.zeros(2 * n)])

    def solve(self, base):
        j0 = float(self.cost(self.x0, [base[0], base[1], 1.0]))
        r = self.solver(x0=self.x0, p=[base[0], base[1], 1.0 / j0])
        stats = self.solver.stats()
        return float(r["f"]) * j0, stats


def ours(base):
    """door-opt optimize --base=X,Y --json."""
    exe = os.environ.get("DOOR_OPT_BIN", str(ROOT / "target" / "release" / "door-opt"))
    arg = f"--base={base[0]},{base[1]}"
    start = time.perf_counter()
    out = subprocess.run([exe, "optimize", arg, "--json"], capture_output=True, text=True, check=True)
    wall = time.perf_counter() - start
    return json.loads(out.stdout), wall


def median_time(f, repeat):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=50, help="solves timed per base and side (median)")
    args = ap.parse_args()
    model = door_opt.Model.paper()
    params = model.params
    task = params["task"]
    cpu = next((line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name")),
               platform.processor()) if os.path.exists("/proc/cpuinfo") else platform.processor()
    print(f"machine: {cpu}, {os.cpu_count()} cores, {platform.platform()}; load average "
          f"{os.getloadavg()[0]:.2f}; RAYON_NUM_THREADS={os.environ['RAYON_NUM_THREADS']}")
    print(f"casadi {ca.__version__} (IPOPT, gcc -O2), door_opt {door_opt.__version__}; median of {args.repeat} solves")
    print(f"{'base':>18} {'nodes':>5} {'J door-opt':>20} {'J CasADi':>20} {'rel diff':>9} "
          f"{'door-opt ms':>11} {'CasADi ms':>9} {'ratio':>6} {'IPOPT it':>8}")
    worst = 0.0
    ratios = []
    # CasADi removes its own generated files when a solver goes away.
    build = tempfile.mkdtemp(prefix="door-casadi-")
    # The generated C goes to the working folder (CasADi's jit_name is relative).
    os.chdir(build)
    for base in BASES:
        reach = model.reach(base)
        t, w = rule(task["duration"], task["segments"], reach["margins"],
                    reach["interior"] if reach["interior"] is not None else np.inf)
        theirs, cli_wall = ours(base)
        if theirs["cost_check"]["nodes"] != len(t):
            raise SystemExit(f"{base}: {len(t)} nodes here, door-opt used {theirs['cost_check']['nodes']}")
        nlp = CasadiSolve(params, t, w, build)
        j, stats = nlp.solve(base)
        if not stats["success"]:
            raise SystemExit(f"{base}: IPOPT: {stats['return_status']}")
        rel = abs(j - theirs["cost"]) / theirs["cost"]
        worst = max(worst, rel)
        ours_s = median_time(lambda: model.optimize(base, samples=2), args.repeat)
        casadi_s = median_time(lambda: nlp.solve(base), args.repeat)
        ratios.append(casadi_s / ours_s)
        print(f"({base[0]:+.3f}, {base[1]:+.3f}) {len(t):5d} {theirs['cost']:20.15f} {j:20.15f} "
              f"{rel:9.1e} {1e3 * ours_s:11.3f} {1e3 * casadi_s:9.3f} {casadi_s / ours_s:6.1f} "
              f"{stats['iter_count']:8d}   (CLI process {1e3 * cli_wall:.1f} ms, "
              f"CasADi compile {nlp.compile_s:.1f} s)")
        del nlp
    shutil.rmtree(build, ignore_errors=True)
    print(f"largest relative difference in J: {worst:.1e}")
    print(f"CasADi + IPOPT time per solve / door-opt's: {', '.join(f'{r:.1f}' for r in ratios)}")
    if worst > 1e-8:
        print("J differs by more than 1e-8 relative", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
