"""Unsteady lift of one chordwise panel: the engine and an independent UVLM against Wagner and
Theodorsen (issue 13 item 4, docs/theory_wing.md "Unsteady lift").

- Impulsive start of a rectangular wing (AR 40, 80 uniform elements, α = 2°, V dt = c/8),
  φ = CL / (2π α) at s = 2 V t / c = 1, 2, 5, 10 against Wagner's function (Jones).
- Pitching about the quarter chord, α = 2° sin ωt at k = ω c / (2V) = 0.2 (AR 20, 40 uniform
  elements, V dt = c/4, 1.5 cycles; amplitude and phase of the last cycle) against Theodorsen.

Each for ``engine.lattice.unsteady`` ``lumped`` (the default ``auto`` for one panel: the apparent
mass of the motion plus the lead ρ (c/10) dΓ/dt), ``added_mass`` (the apparent mass alone) and
``ring`` (the (3c/4) dΓ/dt term), in the engine (particle wake) and in the UVLM below: the same
lumped vortex (bound vortex at c/4, control point at 3c/4, closed rings with the rear segment
on the trailing edge) with a flat ring wake convected rigidly with the freestream (Katz &
Plotkin ch. 13), written here in plain numpy and sharing no code with the engine.

Run::

    python benchmarks/wing_unsteady.py [wagner] [pitch] [--uvlm-only] [--te-offset 0.25]

The UVLM sheds where the engine does (``engine.wake.te_offset``, 0.25) unless told otherwise.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from scipy.special import hankel2

C, V = 1.0, 10.0


def _segments_velocity(p, a, b, g, eps=1e-9):
    """Biot–Savart of straight segments a->b of circulation g at points p (singular core)."""
    r1 = p[:, None, :] - a[None]
    r2 = p[:, None, :] - b[None]
    r0 = b - a
    cr = np.cross(r1, r2)
    c2 = np.sum(cr * cr, -1)
    n1 = np.linalg.norm(r1, axis=-1)
    n2 = np.linalg.norm(r2, axis=-1)
    ok = (c2 > eps * eps * np.sum(r0 * r0, -1)[None]) & (n1 > eps) & (n2 > eps)
    n1, n2, c2 = np.where(ok, n1, 1.0), np.where(ok, n2, 1.0), np.where(ok, c2, 1.0)
    k = g[None] / (4 * np.pi * c2) * np.sum(r0[None] * (r1 / n1[..., None] - r2 / n2[..., None]),
                                            -1)
    return np.sum(np.where(ok, k, 0.0)[..., None] * cr, axis=1)


def _ring_segments(p1, p2, p3, p4):
    return np.concatenate([p1, p2, p3, p4]), np.concatenate([p2, p3, p4, p1])


def uvlm(alpha_fn, ar, n, dt, n_steps, pivot=0.25, unsteady="added_mass", rho=1.0,
         te_offset=0.0):
    """CL(t) and its Kutta–Joukowski part of a rectangular wing pitching about ``pivot`` c.

    ``te_offset``: the rear segment of the surface rings (the vortex shed in the step) and the
    front of the newest wake row lie ``te_offset · V dt`` behind the trailing edge (Katz &
    Plotkin's 0.2-0.3; 0: on it, as the engine sheds).

    Body frame: freestream +x, z up, the wing at rest but for its pitch α(t) (nose up).
    """
    y = np.linspace(-ar * C / 2, ar * C / 2, n + 1)
    u = np.array([V, 0.0, 0.0])
    rows, prev, g_prev, w_prev, out = [], None, np.zeros(n), None, []

    def place(a, xc):
        ca, sa = np.cos(a), np.sin(a)
        return np.stack([np.full(n + 1, (xc - pivot * C) * ca + pivot * C), y,
                         np.full(n + 1, -(xc - pivot * C) * sa)], -1)

    def points(a):
        mid = lambda q: 0.5 * (q[1:] + q[:-1])  # noqa: E731
        return {"q": place(a, 0.25 * C), "te": place(a, C) + te_offset * u * dt,
                "cp": mid(place(a, 0.75 * C)),
                "qm": mid(place(a, 0.25 * C)), "mid": mid(place(a, 0.5 * C))}

    for k in range(n_steps):
        t = k * dt
        a = alpha_fn(t)
        now = points(a)
        if prev is None:  # the state extrapolated back by dt, as the engine does
            prev = points(a - (alpha_fn(dt) - alpha_fn(0.0)))
        nrm = np.tile([np.sin(a), 0.0, np.cos(a)], (n, 1))
        kin = {key: -(now[key] - prev[key]) / dt for key in ("cp", "qm", "mid")}
        rows = [(f + u * dt, r + u * dt, g) for f, r, g in rows]
        if k > 0:
            rows.insert(0, (now["te"].copy(), prev["te"] + u * dt, g_prev.copy()))

        def wake(p, rows=rows):
            if not rows:
                return np.zeros_like(p)
            segs = [_ring_segments(f[:-1], f[1:], r[1:], r[:-1]) for f, r, _ in rows]
            return _segments_velocity(p, np.concatenate([s[0] for s in segs]),
                                      np.concatenate([s[1] for s in segs]),
                                      np.concatenate([np.tile(g, 4) for _, _, g in rows]))

        q, te = now["q"], now["te"]
        a_mat = np.zeros((n, n))
        for j in range(n):
            s1, s2 = _ring_segments(q[j:j + 1], q[j + 1:j + 2], te[j + 1:j + 2], te[j:j + 1])
            a_mat[:, j] = np.sum(_segments_velocity(now["cp"], s1, s2, np.ones(4)) * nrm, -1)
        g = np.linalg.solve(a_mat, -np.sum((u + kin["cp"] + wake(now["cp"])) * nrm, -1))
        s1, s2 = _ring_segments(q[:-1], q[1:], te[1:], te[:-1])
        v_loc = u + kin["qm"] + wake(now["qm"]) + _segments_velocity(now["qm"], s1, s2,
                                                                     np.tile(g, 4))
        f = rho * g[:, None] * np.cross(v_loc, q[1:] - q[:-1])
        f_kj = f.sum(0)[2]
        w = np.sum((u + kin["mid"]) * nrm, -1)
        if k > 0 and unsteady in ("added_mass", "lumped"):
            f += (rho * np.pi * C * C / 4 * np.diff(y) * (w - w_prev) / dt)[:, None] * nrm
        if k > 0 and unsteady == "lumped":  # the lumped vortex's lead, 0.1 c
            f += (rho * 0.1 * C * np.diff(y) * (g - g_prev) / dt)[:, None] * nrm
        elif k > 0 and unsteady == "ring":
            f += (rho * 0.75 * C * np.diff(y) * (g - g_prev) / dt)[:, None] * nrm
        qs = 0.5 * rho * V * V * ar * C * C
        out.append((t, f.sum(0)[2] / qs, f_kj / qs))
        prev, g_prev, w_prev = now, g, w
    return np.array(out)


def engine(alpha_fn, rate_fn, ar, n, dt, n_steps, pivot=0.25, unsteady="added_mass"):
    """The same with the engine's SurfaceCoupling (particle wake, direct/auto evaluation)."""
    from vortexhub.core.config.engine import LatticeSettings, WakeSettings
    from vortexhub.core.config.vehicle import VehicleConfig, build_vehicle
    from vortexhub.core.config.vpm import VPMSettings
    from vortexhub.core.engine.surfaces import SurfaceCoupling
    from vortexhub.core.kinematics.frames import quat_from_euler
    from vortexhub.core.kinematics.vehicle import VehicleState
    from vortexhub.core.vpm.solver import VPMSolver

    veh = build_vehicle(VehicleConfig(surfaces={"wing": {
        "span": ar * C, "chord": C, "n_span": n, "spacing": "uniform",
        "position_B": [pivot * C, 0.0, 0.0]}}))
    cpl = SurfaceCoupling(veh, WakeSettings(), LatticeSettings(unsteady=unsteady),
                          (0.0, 0.0, 0.0), VPMSolver(VPMSettings(evaluator={"mode": "auto"})))
    out = []
    for k in range(n_steps):
        t = k * dt
        st = VehicleState([V * t, 0.0, 0.0], quat_from_euler([0.0, alpha_fn(t), 0.0]),
                          [V, 0.0, 0.0], np.array([0.0, rate_fn(t), 0.0]))
        res = cpl.solve(t, dt, st, rho=1.0)
        qs = 0.5 * V * V * ar * C * C
        out.append((t, -res.loads.force.sum(0)[2] / qs, -res.loads.f_kj.sum(0)[2] / qs))
        cpl.advance(t, dt)
    return np.array(out)


def wagner(s):
    """Jones's approximation of Wagner's function."""
    return 1 - 0.165 * np.exp(-0.0455 * s) - 0.335 * np.exp(-0.3 * s)


def theodorsen_cl(k, a1, pivot=0.25):
    """Complex CL amplitude (CL = Im(z e^{iωt})) of a plate pitching a1 sin ωt about pivot c."""
    h1, h0 = hankel2(1, k), hankel2(0, k)
    ck = h1 / (h1 + 1j * h0)
    om, h = 2 * k * V / C, C / 2
    pa = (pivot * C - h) / h
    lift = (np.pi * h * h * (V * 1j * om - h * pa * (1j * om) ** 2)
            + 2 * np.pi * V * h * ck * (V + h * (0.5 - pa) * 1j * om)) * a1
    return lift / (0.5 * V * V * C)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("cases", nargs="*", default=["wagner", "pitch"])
    ap.add_argument("--uvlm-only", action="store_true")
    ap.add_argument("--te-offset", type=float, default=None,
                    help="UVLM: newest wake vortex this fraction of V dt behind the trailing "
                         "edge (default: the engine's wake.te_offset)")
    args = ap.parse_args()
    if args.te_offset is None:
        from vortexhub.core.config.engine import WakeSettings
        args.te_offset = float(getattr(WakeSettings(), "te_offset", 0.0))
    models = [("uvlm", uvlm)] + ([] if args.uvlm_only else [("engine", None)])
    if "wagner" in args.cases:
        al, dt = np.radians(2.0), C / 8 / V
        print("impulsive start, AR 40, 80 elements, V dt = c/8: error of phi [%] at s = 1 2 5 10")
        for unsteady in ("lumped", "added_mass", "ring"):
            for name, _ in models:
                t0 = time.perf_counter()
                if name == "uvlm":
                    r = uvlm(lambda t: al, 40.0, 80, dt, 41, unsteady=unsteady,
                             te_offset=args.te_offset)
                else:
                    r = engine(lambda t: al, lambda t: 0.0, 40.0, 80, dt, 41, pivot=0.0,
                               unsteady=unsteady)
                s = 2 * V * r[:, 0] / C
                idx = [int(np.argmin(np.abs(s - v))) for v in (1, 2, 5, 10)]
                for col, part in ((1, "published"), (2, "KJ part")):
                    phi = r[:, col] / (2 * np.pi * al)
                    err = [100 * (phi[i] / wagner(s[i]) - 1) for i in idx]
                    print(f"  {name:6s} {unsteady:10s} {part:9s} "
                          + " ".join(f"{e:+6.1f}" for e in err)
                          + f"   ({time.perf_counter() - t0:.0f} s)")
    if "pitch" in args.cases:
        k, a1, dt = 0.2, np.radians(2.0), C / 4 / V
        om = 2 * k * V / C
        n_steps = int(round(1.5 * 2 * np.pi / om / dt)) + 1
        ref = theodorsen_cl(k, a1)
        print("pitch about c/4, k = 0.2, AR 20, 40 elements, V dt = c/4: amplitude [%] and "
              "phase [deg] against Theodorsen")
        for unsteady in ("lumped", "added_mass", "ring"):
            for name, _ in models:
                t0 = time.perf_counter()
                if name == "uvlm":
                    r = uvlm(lambda t: a1 * np.sin(om * t), 20.0, 40, dt, n_steps,
                             unsteady=unsteady, te_offset=args.te_offset)
                else:
                    r = engine(lambda t: a1 * np.sin(om * t),
                               lambda t: a1 * om * np.cos(om * t), 20.0, 40, dt, n_steps,
                               unsteady=unsteady)
                t = r[:, 0]
                last = t >= t[-1] - 2 * np.pi / om + 1e-9
                m = np.c_[np.sin(om * t[last]), np.cos(om * t[last]), np.ones(last.sum())]
                for col, part in ((1, "published"), (2, "KJ part")):
                    a, b, _ = np.linalg.lstsq(m, r[last, col], rcond=None)[0]
                    z = complex(a, b) / ref
                    print(f"  {name:6s} {unsteady:10s} {part:9s} {100 * (abs(z) - 1):+6.1f} % "
                          f"{np.degrees(np.angle(z)):+6.1f} deg   "
                          f"({time.perf_counter() - t0:.0f} s)")


if __name__ == "__main__":
    main()
