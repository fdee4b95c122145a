"""Wing tips in the particle wake: elliptic, rectangular and tapered wings, by near-field mode.

Issue 13 item 1 (docs/theory_wing.md, "Wake near field"). Every case is an untwisted flat-plate
wing (one chordwise panel, no polar, so the drag is induced only) of span 2 m at α = 4°,
V = 10 m/s, steady start (``wake.shed_starting: false``), a step of a quarter root chord
and enough steps for a wake of ``--spans`` spans (default 2). Printed per case and mode:

- CL, against the same-mesh rigid-wake lattice (straight legs 1000 spans long,
  ``lattice.with_straight_wake``) and against lifting-line theory ``2π α AR / (AR + 2)``;
- span efficiency ``e = CL² / (π AR CD)`` (near-field Kutta–Joukowski drag, as the rigid
  lattice's: 1.031 there for the elliptic wing at n = 40);
- flatness of the spanwise loading, ``max |cl/CL_lattice_shape - 1|``: the particle run's
  ``cl / CL`` against the rigid lattice's ``cl / CL`` over every strip but the outermost of
  each tip (for the elliptic wing, where the lattice's own loading is flat within 0.35 %, the
  figure is ``max |cl/CL - 1|``), and the tip strip's ``cl/CL`` for both;
- particles at the end and wall time.

Run::

    python benchmarks/wing_near_field.py [CASE ...] [--modes off,filaments,chord] [--spans 2]
        [--rows R] [--chord-fraction F] [--spacing-fraction F] [--max-per-step P] [--n 40]
        [--spacing uniform|cosine]

CASE: ``ell8`` ``ell4`` (elliptic AR 8, 4), ``rect8`` (rectangular AR 8), ``taper`` (taper 0.3,
AR 8); default all. The first run compiles numba kernels (cached afterwards).
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from vortexhub.core.aero.forces import lattice_loads
from vortexhub.core.aero.lattice import build_lattice, with_straight_wake
from vortexhub.core.bus.scheduler import Bus
from vortexhub.core.bus.time import to_ns
from vortexhub.core.engine.node import AeroEngine
from vortexhub.core.kinematics.frames import dcm_from_euler
from vortexhub.plugins.monitors.aero import AeroMonitor

B, V, RHO, ALPHA = 2.0, 10.0, 1.2, 4.0


def surface(case: str, n: int, spacing: str | None) -> tuple[dict, float]:
    """Surface block and aspect ratio of a case."""
    if case in ("ell8", "ell4"):
        ar = 8.0 if case == "ell8" else 4.0
        s = {"planform": {"type": "elliptic", "span": B, "root_chord": 4 * B / (np.pi * ar)}}
    elif case == "rect8":
        ar = 8.0
        s = {"span": B, "chord": B / ar}
    elif case == "taper":
        ar, lam = 8.0, 0.3
        s = {"span": B, "chord": 2 * B / (ar * (1 + lam)), "taper": lam}
    else:
        raise SystemExit(f"unknown case {case!r}")
    s.update({"n_span": n, "n_chord": 1})
    if spacing:
        s["spacing"] = spacing
    return s, ar


def engine_cfg(surf: dict, wake: dict) -> dict:
    return {"rho": RHO, "state": {"v_N": [V, 0.0, 0.0], "euler_deg": [0.0, ALPHA, 0.0]},
            "vehicle": {"surfaces": {"wing": surf}},
            "wake": {"shed_starting": False, **wake},
            "vpm": {"evaluator": {"mode": "auto"}}}


def rigid_lattice(mesh, length: float = 1000 * B) -> tuple[float, float, np.ndarray]:
    """CL, near-field CD and sectional cl of the same mesh with a straight rigid wake of
    ``length`` [m] (default 1000 spans)."""
    nodes = mesh.nodes_B @ dcm_from_euler([0.0, np.radians(ALPHA), 0.0]).T
    lat = build_lattice([nodes], [mesh.name], [mesh.eta_nodes], [mesh.chord_strip], [True])
    u = np.array([-V, 0.0, 0.0])
    lw = with_straight_wake(lat, u, length)
    g = np.linalg.solve(lw.normalwash_matrix(), -(lat.normal @ u))
    loads = lattice_loads(lat, g, None, 0.0, u + lw.velocity(lat.bound_mid, g), RHO, None)
    F = loads.force.sum(0)
    q = 0.5 * RHO * V * V
    return -F[2] / (q * mesh.area), -F[0] / (q * mesh.area), 2 * g / (V * mesh.chord_strip)


def trefftz_e(gamma: np.ndarray, y_nodes: np.ndarray) -> float:
    """Span efficiency of the loading ``gamma`` in the Trefftz plane (planar wake).

    Γ(y) is taken piecewise linear through the strip centres and zero at the tips, so the
    trailing vorticity is a sheet of piecewise constant strength ``s_k = dΓ/dy`` on the pieces
    [a_k, b_k]; its downwash is ``w(y) = Σ_k s_k / (2π) ln|(y - a_k)/(y - b_k)|`` and
    ``e = L² / (π q b² D_i) = 4 (∫Γ dy)² / (π b² ∫Γ w dy)``. Both integrals are exact: ∫Γ dy
    by the trapezoid rule, and, by parts (Γ = 0 at the tips),
    ``∫Γ w dy = -(1/2π) Σ_k Σ_m s_k s_m ∫_k ∫_m ln|y - η| dη dy``, whose rectangle integrals
    are ``G(b_k - a_m) - G(a_k - a_m) - G(b_k - b_m) + G(a_k - b_m)`` with
    ``G(u) = u²/2 ln|u| - 3u²/4`` (G'' = ln|u|). So Munk's bound e <= 1 holds to round-off (an
    elliptic Γ sampled at 40 uniform strips gives 0.9941, at 160 0.9985; an 8-point Gauss rule
    per piece on the log-singular integrand had given 0.995 and 0.998, and put cosine-spaced
    elliptic loadings at 1.00004-1.00008). Unlike
    the near-field Kutta–Joukowski drag it depends on the loading only, not on how well the
    downwash at the lifting line is resolved. ``gamma`` in any unit (it cancels).
    """
    y = np.asarray(y_nodes, dtype=float)
    ys = np.r_[y[0], 0.5 * (y[1:] + y[:-1]), y[-1]]
    gs = np.r_[0.0, np.asarray(gamma, dtype=float), 0.0]
    a, b = ys[:-1], ys[1:]
    slope = np.diff(gs) / (b - a)

    def big_g(u):
        au = np.abs(u)
        return 0.5 * u * u * np.log(np.where(au > 0.0, au, 1.0)) - 0.75 * u * u

    rect = (big_g(b[:, None] - a[None, :]) - big_g(a[:, None] - a[None, :])
            - big_g(b[:, None] - b[None, :]) + big_g(a[:, None] - b[None, :]))
    gamma_w = -(slope @ rect @ slope) / (2 * np.pi)
    lift = np.sum(0.5 * (gs[1:] + gs[:-1]) * (b - a))
    span = y[-1] - y[0]
    return float(4 * lift ** 2 / (np.pi * span * span * gamma_w))


def run_case(case: str, mode: str, n: int, spacing: str | None, spans: float,
             near: dict) -> dict:
    surf, ar = surface(case, n, spacing)
    wake = {"near_field": {"mode": mode, **near}}
    eng = AeroEngine("aero", engine_cfg(surf, wake))
    mesh = eng.vehicle.surfaces[0].mesh
    c_root = float(np.max(mesh.chord_strip))
    dt = 0.25 * c_root / V
    steps = int(np.ceil(spans * B / (V * dt)))
    mon = AeroMonitor("monitor", {"plots": False, "csv": False})
    t0 = time.perf_counter()
    report = Bus([eng, mon], to_ns(dt), steps).run()
    wall = time.perf_counter() - t0
    if report.errors:
        raise RuntimeError(f"{case} {mode} {near}: " + "; ".join(map(str, report.errors)))
    CL = float(mon.history("aero/CL")[-1])
    CD = float(mon.history("aero/CD")[-1])
    cl = np.asarray(mon.spanwise("wing")["last"]["cl_span"])
    CLr, CDr, clr = rigid_lattice(mesh)
    CLw, CDw, _ = rigid_lattice(mesh, steps * V * dt)  # as long as the particle wake
    inner = np.ones(n, bool)
    inner[[0, -1]] = False
    flat = float(np.max(np.abs((cl[inner] / CL) / (clr[inner] / CLr) - 1)))
    flat_abs = float(np.max(np.abs(cl[inner] / CL - 1)))
    llt = 2 * np.pi * np.radians(ALPHA) * ar / (ar + 2)
    return {"case": case, "mode": mode, "AR": ar, "n": n, "steps": steps, "dt": dt,
            "CL": CL, "CL_lat": CLr, "dCL_lat": CL / CLr - 1, "dCL_llt": CL / llt - 1,
            "e": CL ** 2 / (np.pi * ar * CD), "e_lat": CLr ** 2 / (np.pi * ar * CDr),
            "e_lat_L": CLw ** 2 / (np.pi * ar * CDw), "CL_lat_L": CLw,
            "flat_vs_lat": flat, "flat": flat_abs, "tip": float(cl[-1] / CL),
            "tip_lat": float(clr[-1] / CLr), "tip2": float(cl[-2] / CL),
            "tip2_lat": float(clr[-2] / CLr),
            # Trefftz-plane span efficiency of the loading (Γ ∝ c cl), run and lattice
            "e_T": trefftz_e(mesh.chord_strip * cl, mesh.eta_nodes),
            "e_T_lat": trefftz_e(mesh.chord_strip * clr, mesh.eta_nodes),
            "n_particles": int(eng.field.n),
            "wall_s": wall}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("cases", nargs="*", default=["ell8", "ell4", "rect8", "taper"])
    ap.add_argument("--modes", default="off,filaments")
    ap.add_argument("--spans", type=float, default=2.0)
    ap.add_argument("--n", type=int, default=40)
    ap.add_argument("--spacing", default=None)
    ap.add_argument("--chord-fraction", type=float, default=None)
    ap.add_argument("--spacing-fraction", type=float, default=None)
    ap.add_argument("--max-per-step", type=int, default=None)
    ap.add_argument("--rows", type=int, default=None)
    a = ap.parse_args()
    near = {}
    if a.chord_fraction is not None:
        near["chord_fraction"] = a.chord_fraction
    if a.spacing_fraction is not None:
        near["spacing_fraction"] = a.spacing_fraction
    if a.max_per_step is not None:
        near["max_per_step"] = a.max_per_step
    if a.rows is not None:
        near["rows"] = a.rows
    print(f"load {os.getloadavg()[0]:.2f} on {os.cpu_count()} CPUs; near_field {near}",
          flush=True)
    hdr = ("case mode n steps | CL CL_lat dCL_lat dCL_llt | e e_lat e_lat_L | flat_vs_lat flat | "
           "tip tip_lat tip2 tip2_lat | e_T e_T_lat | particles wall")
    print(hdr)
    for case in a.cases:
        for mode in a.modes.split(","):
            try:
                r = run_case(case, mode, a.n, a.spacing, a.spans, near)
            except RuntimeError as exc:
                print(f"{case} {mode} failed: {exc}", flush=True)
                continue
            print(f"{r['case']} {r['mode']} {r['n']} {r['steps']} | {r['CL']:.4f} "
                  f"{r['CL_lat']:.4f} {100 * r['dCL_lat']:+.2f}% {100 * r['dCL_llt']:+.2f}% | "
                  f"{r['e']:.3f} {r['e_lat']:.3f} {r['e_lat_L']:.3f} | "
                  f"{100 * r['flat_vs_lat']:.2f}% "
                  f"{100 * r['flat']:.2f}% | {r['tip']:.3f} {r['tip_lat']:.3f} "
                  f"{r['tip2']:.3f} {r['tip2_lat']:.3f} | {r['e_T']:.4f} {r['e_T_lat']:.4f} | "
                  f"{r['n_particles']} "
                  f"{r['wall_s']:.1f}s", flush=True)


if __name__ == "__main__":
    main()
