"""The 3-3 parameter homotopy: cablestatics' tracker against bertini2's, on the same paths.

bertini2 (the Python package ``bertini2`` on PyPI, imported as ``bertini``) is GPL: it is a
benchmark peer only, never a dependency of cablestatics, and lives in its own virtual environment,
made by ``bash scripts/bench_peers_env.sh`` (``/tmp/cablestatics-peers-venv`` unless
``PEERS_VENV`` says otherwise). This script does not import bertini into the environment of
cablestatics: run from the package's environment, it times cablestatics there and runs itself
again in the peers' environment (``--bertini-only``) for bertini2's side; the two exchange JSON.

bertini2 tracks the same start solutions along the same parameter path as cablestatics:

- the start system is the stored one of the core crate, ``crates/cablestatics-core/data/
  start_m3.txt`` (a generic complex parameter point ``p*`` and its 156 solutions, read here from
  the text file);
- the target is the Table III robot (``examples/robots/table3.toml``) scaled as
  ``Scaling::params`` does (anchors' centroid to the origin, unit length ``L`` = the larger of the
  anchors' spread, the platform's radius and the longest cable; unit load along gravity), with a
  fixed complex chart ``c`` drawn from ``--chart-seed``;
- the homotopy is the straight segment in parameter space, ``F(z; p(t))`` with
  ``p(t) = p_target + t (p* - p_target)``, tracked by bertini2 from ``t = 1`` to ``t = 0``
  (cablestatics' ``s`` is ``1 - t``), with bertini2's own pre-endgame tracking, endgame and
  post-processing.

The m-m system (``systems/mm.rs``): unknowns ``x`` (3), quaternion ``e`` on the chart
``c . e = 1`` (4) and ``lambda`` (3); equations chart, ``s_i . s_i - rho_i^2``,
``sum_i lambda_i s_i - g``, ``sum_i lambda_i r_i x (x - a_i)``, with
``r_i = Rhat(e) b_i / (e . e)``.
bertini2's adaptive precision needs a polynomial homotopy, so the division is written with one
more unknown ``w`` and one more equation ``w (e . e) - 1 = 0`` (start value ``w = 1 / (e . e)``):
the same paths, projected, and the spurious points ``e . e = 0`` stay out as in the rational
form.

Reported per precision model (``double``, ``adaptive``): wall time, time per path, paths that
ended successfully, distinct finite endpoints, real ones (``x``, ``lambda`` real, ``e`` a complex
multiple of a real quaternion), and, next to cablestatics, how many of cablestatics' real
solutions of the 3-3 subset bertini2 reached. cablestatics' time is the 3-3 subset's own time in
``cablestatics.solve`` (``report["subsets"]``; tracking, refinement, certification), median of
``--repeat`` runs on one thread; bertini2 runs on ``--threads`` threads (default 1).

Run: ``bash scripts/bench_peers_env.sh`` once, then ``python benches/peer_bertini2.py [--mptype
double,adaptive] [--repeat R] [--paths N] [--json]``.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
import statistics
import subprocess
import sys
import time
import tomllib
from collections.abc import Sequence
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
START_FILE = ROOT / "crates" / "cablestatics-core" / "data" / "start_m3.txt"
ROBOT_FILE = ROOT / "examples" / "robots" / "table3.toml"
DEFAULT_VENV = Path("/tmp/cablestatics-peers-venv")
#: Imaginary parts below this, relative to the size of each group, count as zero.
REAL_TOL = 1e-8
#: Endpoints closer than this (scaled units, max norm) are the same.
SAME_TOL = 1e-8


# --- the system, in numpy --------------------------------------------------------------------


def parse_start(path: Path) -> tuple[int, np.ndarray, np.ndarray]:
    """Read a stored start system (the text form of ``StartData::to_text``).

    Parameters
    ----------
    path : Path
        ``start_m{m}.txt``.

    Returns
    -------
    m : int
        Number of taut cables.
    params : ndarray of complex, shape (7 m + 7,)
        ``p*``: anchors (3m), attach points (3m), ``rho^2`` (m), load (3), chart (4).
    solutions : ndarray of complex, shape (K, 7 + m)
        The start solutions ``(x, e, lambda)``.
    """
    rows = [
        line.split()
        for line in path.read_text().splitlines()
        if line.strip() and not line.lstrip().startswith("#")
    ]

    def header(k: int, key: str) -> int:
        if rows[k][0] != key:
            raise ValueError(f"{path}: expected `{key}`, found {' '.join(rows[k])!r}")
        return int(rows[k][1])

    m = header(0, "m")
    n_params = header(2, "params")
    params = np.array([complex(float(re), float(im)) for re, im in rows[3 : 3 + n_params]])
    count = header(3 + n_params, "solutions")
    flat = [complex(float(re), float(im)) for re, im in rows[4 + n_params :]]
    if len(params) != 7 * m + 7 or len(flat) != count * (7 + m):
        raise ValueError(f"{path}: wrong number of entries")
    return m, params, np.array(flat).reshape(count, 7 + m)


def robot_arrays(path: Path) -> dict[str, np.ndarray]:
    """Anchors, attach points relative to G, lengths and the unit gravity of a robot file.

    Parameters
    ----------
    path : Path
        A robot TOML file (README's format) with lengths.

    Returns
    -------
    dict
        ``anchors`` (n, 3), ``attach`` (n, 3) relative to the centre of mass, ``lengths`` (n,),
        ``gravity`` (3,) unit, ``weight`` float.
    """
    data = tomllib.loads(path.read_text())
    cables = data["cable"]
    com = np.asarray(data.get("center_of_mass", [0.0, 0.0, 0.0]), dtype=float)
    gravity = np.asarray(data.get("gravity", [0.0, 0.0, -1.0]), dtype=float)
    return {
        "anchors": np.array([c["anchor"] for c in cables], dtype=float),
        "attach": np.array([c["attach"] for c in cables], dtype=float) - com,
        "lengths": np.array([c["length"] for c in cables], dtype=float),
        "gravity": gravity / np.linalg.norm(gravity),
        "weight": np.array(float(data["weight"])),
    }


def fixed_chart(seed: int) -> np.ndarray:
    """A fixed complex chart ``c`` (standard complex normal entries) drawn from ``seed``.

    Parameters
    ----------
    seed : int
        Seed.

    Returns
    -------
    ndarray of complex, shape (4,)
    """
    rng = np.random.default_rng(seed)
    return (rng.normal(size=4) + 1j * rng.normal(size=4)) / np.sqrt(2.0)


def scaled_params(robot: dict[str, np.ndarray], chart: np.ndarray) -> tuple[np.ndarray, dict]:
    """The target parameters of the m-m system of all the robot's cables, as
    ``Scaling::params`` makes them (``systems/mod.rs``), and the scaling.

    Parameters
    ----------
    robot : dict
        From :func:`robot_arrays`.
    chart : ndarray of complex, shape (4,)
        The chart ``c``.

    Returns
    -------
    params : ndarray of complex, shape (7 m + 7,)
    scaling : dict
        ``center`` (3,) and ``length`` (float).
    """
    a, b, rho = robot["anchors"], robot["attach"], robot["lengths"]
    center = a.mean(axis=0)
    length = max(
        float(np.max(np.linalg.norm(a - center, axis=1))),
        float(np.max(np.linalg.norm(b, axis=1))),
        float(np.max(rho)),
    )
    params = np.concatenate(
        [
            ((a - center) / length).ravel(),
            (b / length).ravel(),
            (rho / length) ** 2,
            robot["gravity"],
            chart,
        ]
    ).astype(complex)
    return params, {"center": center, "length": length}


def _split(params: np.ndarray, m: int) -> tuple[np.ndarray, ...]:
    return (
        params[: 3 * m].reshape(m, 3),
        params[3 * m : 6 * m].reshape(m, 3),
        params[6 * m : 7 * m],
        params[7 * m : 7 * m + 3],
        params[7 * m + 3 :],
    )


def _rhat(e: np.ndarray, b: np.ndarray) -> np.ndarray:
    w, v = e[0], e[1:]
    return b * (w * w - v @ v) + 2.0 * (v @ b) * v + 2.0 * w * np.cross(v, b)


def residual(z: np.ndarray, params: np.ndarray, m: int) -> np.ndarray:
    """``F(z; p)`` of the m-m system, rational form, as ``MmParams::residual`` computes it.

    Parameters
    ----------
    z : ndarray of complex, shape (7 + m,)
        ``(x, e, lambda)``.
    params : ndarray of complex, shape (7 m + 7,)
        The parameters.
    m : int
        Number of taut cables.

    Returns
    -------
    ndarray of complex, shape (7 + m,)
    """
    a, b, rho2, load, chart = _split(params, m)
    x, e, lam = z[:3], z[3:7], z[7 : 7 + m]
    q = e @ e
    out = [chart @ e - 1.0]
    force = -load.astype(complex)
    moment = np.zeros(3, dtype=complex)
    for i in range(m):
        r = _rhat(e, b[i]) / q
        u = x - a[i]
        s = u + r
        out.append(s @ s - rho2[i])
        force = force + lam[i] * s
        moment = moment + lam[i] * np.cross(r, u)
    return np.concatenate([np.array(out), force, moment])


def real_point(z: np.ndarray, tol: float = REAL_TOL) -> tuple[np.ndarray, np.ndarray] | None:
    """``(x, unit quaternion)`` if ``z`` is real (``mm::real_point``), else None.

    Parameters
    ----------
    z : ndarray of complex, shape (7 + m,)
        A point ``(x, e, lambda)``.
    tol : float
        Relative tolerance on the imaginary parts.

    Returns
    -------
    tuple of ndarray or None
    """
    xl = np.concatenate([z[:3], z[7:]])
    if np.any(np.abs(xl.imag) > tol * max(1.0, float(np.max(np.abs(xl))))):
        return None
    e = z[3:7]
    big = int(np.argmax(np.abs(e)))
    size = float(np.abs(e[big]))
    if size == 0.0 or not np.isfinite(size):
        return None
    q = e / (e[big] / size)
    if np.any(np.abs(q.imag) > tol * size):
        return None
    return z[:3].real, q.real / np.linalg.norm(q.real)


# --- bertini2's side -------------------------------------------------------------------------


def build_systems(bertini, pstar: np.ndarray, ptarget: np.ndarray, m: int):
    """bertini2's homotopy ``F(z; ptarget + t (pstar - ptarget))`` and target ``F(z; ptarget)``,
    polynomial (with ``w (e . e) = 1``), in the variables ``x, e, lambda, w``."""
    from bertini.symbolics import Complex

    def const(v: complex):
        return Complex(repr(float(v.real)), repr(float(v.imag)))

    x = [bertini.Variable(f"x{k}") for k in range(3)]
    e = [bertini.Variable(f"e{k}") for k in range(4)]
    lam = [bertini.Variable(f"l{k}") for k in range(m)]
    w = bertini.Variable("w")
    t = bertini.Variable("t")

    def dot(p, q):
        return sum((p[k] * q[k] for k in range(1, len(p))), p[0] * q[0])

    def cross(p, q):
        return [p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]]

    def system(path: bool):
        if path:
            p = [const(pt) + const(ps - pt) * t for pt, ps in zip(ptarget, pstar, strict=True)]
        else:
            p = [const(pt) for pt in ptarget]
        anchors = [p[3 * i : 3 * i + 3] for i in range(m)]
        attach = [p[3 * m + 3 * i : 3 * m + 3 * i + 3] for i in range(m)]
        rho2, load, chart = p[6 * m : 7 * m], p[7 * m : 7 * m + 3], p[7 * m + 3 :]
        v = e[1:]
        functions = [dot(chart, e) - 1]
        force = [-load[k] for k in range(3)]
        moment = [0, 0, 0]
        for i in range(m):
            b = attach[i]
            vb, vxb, scal = dot(v, b), cross(v, b), e[0] * e[0] - dot(v, v)
            r = [w * (b[k] * scal + 2 * vb * v[k] + 2 * e[0] * vxb[k]) for k in range(3)]
            u = [x[k] - anchors[i][k] for k in range(3)]
            s = [u[k] + r[k] for k in range(3)]
            functions.append(dot(s, s) - rho2[i])
            rxu = cross(r, u)
            force = [force[k] + lam[i] * s[k] for k in range(3)]
            moment = [moment[k] + lam[i] * rxu[k] for k in range(3)]
        functions += force + moment
        functions.append(w * dot(e, e) - 1)
        out = bertini.System()
        out.add_variable_group(x + e + lam + [w])
        if path:
            out.add_path_variable(t)
        for f in functions:
            out.add_function(f)
        return out

    return system(True), system(False)


def _distinct(points: list[np.ndarray]) -> list[np.ndarray]:
    kept: list[np.ndarray] = []
    for z in points:
        if not any(float(np.max(np.abs(z - k))) < SAME_TOL for k in kept):
            kept.append(z)
    return kept


def _setting(text: str) -> tuple[str, object]:
    """``KEY=VALUE`` of ``--set``, the value as an int, a float or a string."""
    key, _, value = text.partition("=")
    for kind in (int, float):
        try:
            return key.strip(), kind(value)
        except ValueError:
            pass
    return key.strip(), value.strip()


def run_bertini(
    mptypes: Sequence[str], paths: int, chart_seed: int, settings: Sequence[str] = ()
) -> dict[str, object]:
    """Track the stored 3-3 start solutions to the Table III robot with bertini2.

    Parameters
    ----------
    mptypes : sequence of str
        bertini2 precision models to run (``"double"``, ``"adaptive"``, ``"multiple"``).
    paths : int
        Number of start solutions to track (0: all 156).
    chart_seed : int
        Seed of the fixed complex chart.
    settings : sequence of str
        ``KEY=VALUE`` settings of bertini2's solver (``solver.set``), e.g. ``level=1`` (no
        security checks of the endpoints' norms); by default bertini2's own defaults.

    Returns
    -------
    dict
        ``version``, ``threads``, ``settings``, ``start_residual`` and one entry per precision
        model in ``runs`` (``seconds``, ``per_path``, ``paths``, ``success``, ``codes``, ``finite``,
        ``distinct``, ``real`` and the real solutions in robot units, ``real_solutions``).
    """
    import bertini

    m, pstar, starts = parse_start(START_FILE)
    if paths:
        starts = starts[:paths]
    robot = robot_arrays(ROBOT_FILE)
    ptarget, scaling = scaled_params(robot, fixed_chart(chart_seed))
    start_residual = max(float(np.max(np.abs(residual(z, pstar, m)))) for z in starts)
    lifted = [np.concatenate([z, [1.0 / (z[3:7] @ z[3:7])]]) for z in starts]
    homotopy, target = build_systems(bertini, pstar, ptarget, m)
    out: dict[str, object] = {
        "version": bertini.__version__,
        "threads": os.environ.get("BERTINI_NUM_THREADS", "default"),
        "settings": list(settings),
        "start_residual": start_residual,
        "runs": {},
    }
    for mptype in mptypes:
        solver = bertini.HomotopySolver(homotopy, lifted, target, mptype=mptype)
        if settings:
            solver.set(**dict(_setting(kv) for kv in settings))
        t0 = time.perf_counter()
        solver.solve()
        seconds = time.perf_counter() - t0
        recalled = int(solver.num_paths_recalled())
        meta = list(solver.solution_metadata())
        ends = [np.array([complex(c) for c in p])[: 7 + m] for p in solver.all_solutions()]
        codes: dict[str, int] = {}
        good: list[np.ndarray] = []
        for md, z in zip(meta, ends, strict=True):
            code = str(md.endgame_success_code).rsplit(".", 1)[-1]
            codes[code] = codes.get(code, 0) + 1
            ok = code == "Success" and md.is_finite and np.all(np.isfinite(z))
            if ok and float(np.max(np.abs(residual(z, ptarget, m)))) < 1e-8:
                good.append(z)
        distinct = _distinct(good)
        real = [rp for z in distinct if (rp := real_point(z)) is not None]
        out["runs"][mptype] = {
            "seconds": seconds,
            "per_path": seconds / len(lifted),
            "paths": len(lifted),
            "recalled": recalled,
            "success": codes.get("Success", 0),
            "codes": codes,
            "finite": len(good),
            "distinct": len(distinct),
            "real": len(real),
            "real_solutions": [
                {
                    "position": (x * scaling["length"] + scaling["center"]).tolist(),
                    "quaternion": q.tolist(),
                }
                for x, q in real
            ],
        }
    return out


# --- cablestatics' side and the driver -------------------------------------------------------


def run_cablestatics(repeat: int) -> dict[str, object]:
    """Time the 3-3 subset of ``cablestatics.solve`` on the Table III robot, one thread.

    Parameters
    ----------
    repeat : int
        Number of runs (the median is reported).

    Returns
    -------
    dict
        ``seconds`` (median subset time), ``per_path``, ``paths``, ``failed``, ``real``, the
        whole solve's median ``solve_seconds`` and the real solutions of the subset.
    """
    import cablestatics as cs

    robot = cs.load_robot(ROBOT_FILE)
    subset_times, solve_times = [], []
    result = None
    for _ in range(max(1, repeat)):
        t0 = time.perf_counter()
        result = cs.solve(robot, all=True, threads=1, progress=False)
        solve_times.append(time.perf_counter() - t0)
        sub = next(s for s in result.report["subsets"] if list(s["taut"]) == [0, 1, 2])
        subset_times.append(float(sub["seconds"]))
    assert result is not None
    seconds = statistics.median(subset_times)
    eqs = [eq for eq in result.equilibria if list(eq.taut) == [0, 1, 2] and eq.family is None]
    return {
        "version": cs.__version__ if hasattr(cs, "__version__") else "?",
        "seconds": seconds,
        "per_path": seconds / int(sub["paths"]),
        "paths": int(sub["paths"]),
        "failed": int(sub["failed"]),
        "real": int(sub["real"]),
        "solve_seconds": statistics.median(solve_times),
        "real_solutions": [
            {"position": eq.position.tolist(), "quaternion": eq.quaternion.tolist()} for eq in eqs
        ],
    }


def _same_pose(p: dict, q: dict, tol: float = 1e-6) -> bool:
    dx = np.max(np.abs(np.subtract(p["position"], q["position"])))
    qa, qb = np.asarray(p["quaternion"]), np.asarray(q["quaternion"])
    dq = min(np.max(np.abs(qa - qb)), np.max(np.abs(qa + qb)))
    return bool(dx < tol * 10 and dq < tol)


def _peers_python() -> Path:
    return Path(os.environ.get("PEERS_VENV", DEFAULT_VENV)) / "bin" / "python"


def _bertini_in_venv(args: argparse.Namespace) -> dict[str, object] | str:
    """bertini2's results from the peers' environment, or why they are unavailable."""
    python = _peers_python()
    if not python.exists():
        return (
            f"bertini2 is not installed: no peers environment at {python.parent.parent}; "
            "create it with `bash scripts/bench_peers_env.sh` (PEERS_VENV=DIR to choose where)"
        )
    cmd = [
        str(python),
        str(Path(__file__).resolve()),
        "--bertini-only",
        "--json",
        "--mptype",
        args.mptype,
        "--paths",
        str(args.paths),
        "--chart-seed",
        str(args.chart_seed),
        "--threads",
        str(args.threads),
    ]
    for kv in args.set:
        cmd += ["--set", kv]
    proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        return f"bertini2 run failed ({' '.join(cmd)}):\n{proc.stderr.strip()}"
    return json.loads(proc.stdout)


def _report(bertini: dict | str, ours: dict | None) -> str:
    lines = []
    if ours is not None:
        lines.append(
            f"cablestatics {ours['version']}: 3-3 subset of Table III, {ours['paths']} paths in "
            f"{1e3 * ours['seconds']:.1f} ms on 1 thread ({1e6 * ours['per_path']:.1f} us/path, "
            f"{ours['failed']} failed, {ours['real']} real; whole solve "
            f"{1e3 * ours['solve_seconds']:.1f} ms)"
        )
    if isinstance(bertini, str):
        lines.append(f"bertini2 UNAVAILABLE: {bertini}")
        return "\n".join(lines)
    lines.append(
        f"bertini2 {bertini['version']} (threads: {bertini['threads']}; settings: "
        f"{', '.join(bertini['settings']) or 'defaults'}); stored start points' "
        f"largest residual {bertini['start_residual']:.1e}"
    )
    head = (
        f"{'mptype':<9} {'paths':>5} {'seconds':>8} {'ms/path':>8} {'success':>7} "
        f"{'distinct':>8} {'real':>4} {'ratio':>7} {'cs real reached':>15}"
    )
    lines += [head, "-" * len(head)]
    for mptype, r in bertini["runs"].items():
        ratio = r["per_path"] / ours["per_path"] if ours else float("nan")
        reached = "-"
        if ours is not None:
            hit = sum(
                any(_same_pose(c, b) for b in r["real_solutions"]) for c in ours["real_solutions"]
            )
            reached = f"{hit}/{len(ours['real_solutions'])}"
        lines.append(
            f"{mptype:<9} {r['paths']:>5} {r['seconds']:>8.2f} {1e3 * r['per_path']:>8.2f} "
            f"{r['success']:>7} {r['distinct']:>8} {r['real']:>4} {ratio:>7.1f} {reached:>15}"
        )
        lines.append(f"          endgame codes: {r['codes']}; recalled paths: {r['recalled']}")
    lines.append("ratio: bertini2's time per path over cablestatics'")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """Command line."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mptype", default="double,adaptive", help="bertini2 precision models")
    ap.add_argument("--paths", type=int, default=0, help="track only the first N paths (0: all)")
    ap.add_argument("--repeat", type=int, default=5, help="runs of cablestatics (median)")
    ap.add_argument("--threads", type=int, default=1, help="bertini2 threads")
    ap.add_argument("--chart-seed", type=int, default=0, help="seed of the fixed complex chart")
    ap.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="a bertini2 solver setting (repeatable), e.g. level=1",
    )
    ap.add_argument("--bertini-only", action="store_true", help="bertini2's side only")
    ap.add_argument("--json", action="store_true", help="print the results as JSON")
    args = ap.parse_args(argv)
    mptypes = [s.strip() for s in args.mptype.split(",") if s.strip()]
    os.environ["BERTINI_NUM_THREADS"] = str(args.threads)
    # No records directory (./bertini_output) and so no recall of an earlier solve, which would
    # skip the tracking that is timed here.
    os.environ["BERTINI_RECORDS_DIR"] = "none"

    if args.bertini_only:
        if importlib.util.find_spec("bertini") is None:
            print("bertini2 is not installed here: run scripts/bench_peers_env.sh", file=sys.stderr)
            return 2
        data = run_bertini(mptypes, args.paths, args.chart_seed, args.set)
        print(json.dumps(data) if args.json else _report(data, None))
        return 0

    ours = run_cablestatics(args.repeat) if importlib.util.find_spec("cablestatics") else None
    theirs: dict | str
    if importlib.util.find_spec("bertini") is not None:
        theirs = run_bertini(mptypes, args.paths, args.chart_seed, args.set)
    else:
        theirs = _bertini_in_venv(args)
    if args.json:
        print(json.dumps({"cablestatics": ours, "bertini2": theirs}, indent=2))
    else:
        print(_report(theirs, ours))
    return 0 if isinstance(theirs, dict) else 3


if __name__ == "__main__":
    sys.exit(main())
