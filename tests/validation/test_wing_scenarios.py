"""The three lifting-surface scenarios, full length (``pytest -m validation``).

References
----------
- Weber & Brebner (1958), 45° swept wing, AR 5, α = 4.2°: CL = 0.238 (Table 4B), sectional
  lift Table 3 (``../shared/validation/weber_brebner_swept_wing``). Tolerance: the issue's 1 %
  on CL; the sectional RMS bound 0.02 is the scatter of the potential-flow predictions listed
  in SOURCES.md around the measured distribution (lifting line, panel, VSPAERO).
- Grid convergence: CL changes by less than 0.5 % with spanwise elements and time steps both
  doubled (the issue's criterion).
- Heaving wing (FLOWUnsteady's heaving-wing example): CL > 0 throughout, CD < 0 (thrust) in
  part of the stroke at reduced frequency 0.79.
- Tandem canard: the main wing's CL oscillates at the canard's frequency 157/(2π) Hz (FFT,
  within 5 %), the inboard sectional lift varies much more than the outboard (2y/b > 0.7).
"""

from pathlib import Path

import numpy as np
import pytest

from vortexhub.core.bus.harness import Recorder
from vortexhub.core.bus.scheduler import Bus
from vortexhub.core.config import load_scenario

WEBER = Path("/work/shared/validation/weber_brebner_swept_wing")
pytestmark = pytest.mark.validation


def run_recorded(name: str, overrides=()):
    """Run a packaged scenario's plugins (no logger, no monitor) and record every fixed-shape
    output over the ticks."""
    sc = load_scenario(name, list(overrides) + ["plugins.log.enabled=false"])
    plugins = [e.cls(n, e.config) for n, e in sc.plugins.items() if e.role == "participant"]
    outs = [s for p in plugins for s in p.spec().outputs if not s.variable]
    rec = Recorder("recorder", outs)
    Bus(plugins + [rec], sc.run.dt_ns, sc.run.n_steps).run()
    data = {k: np.array(v) for k, v in rec.records.items()}
    data["t"] = np.arange(sc.run.n_steps + 1) * sc.run.dt_ns * 1e-9
    return data


def weber_sectional_rms(eta, cl):
    """RMS of the computed minus the measured sectional cl at the stations of Table 3."""
    tab = np.genfromtxt(WEBER / "weber_table3_sectional_cl.csv", delimiter=",", names=True)
    rows = tab[(np.abs(tab["alpha_deg"] - 4.2) < 1e-9) & np.isfinite(tab["cl"])]
    right = eta > 0
    calc = np.interp(rows["y_over_semispan_2y_b"], eta[right], cl[right])
    return float(np.sqrt(np.mean((calc - rows["cl"]) ** 2)))


def test_swept_wing_default_resolution():
    d = run_recorded("swept_wing")
    cl = d["aero/CL"][-1]
    assert cl == pytest.approx(0.238, rel=0.01)
    rms = weber_sectional_rms(d["aero/wing/eta_span"][-1], d["aero/wing/cl_span"][-1])
    print(f"swept wing: CL {cl:.4f}, CD {d['aero/CD'][-1]:.5f}, sectional cl RMS {rms:.4f}")
    assert rms < 0.02
    assert d["aero/CD"][-1] == pytest.approx(0.005, rel=0.25)


def test_swept_wing_grid_convergence():
    base = run_recorded("swept_wing")
    sc = load_scenario("swept_wing")
    n = sc.engine.vehicle.surfaces["wing"].n_span
    fine = run_recorded("swept_wing", [f"engine.vehicle.surfaces.wing.n_span={2 * n}",
                                       f"run.dt={sc.run.dt / 2}",
                                       f"run.steps={2 * sc.run.n_steps}"])
    cl0, cl1 = base["aero/CL"][-1], fine["aero/CL"][-1]
    print(f"grid convergence: CL {cl0:.5f} -> {cl1:.5f}")
    assert abs(cl1 - cl0) / abs(cl0) < 0.005


def test_heaving_wing_thrust_in_part_of_stroke():
    d = run_recorded("heaving_wing")
    t = d["t"]
    cycle = 2 * np.pi / 157.0
    late = t > cycle  # after the impulsive start
    cl, cd = d["aero/CL"][late], d["aero/CD"][late]
    print(f"heaving: CL in [{cl.min():.3f}, {cl.max():.3f}], CD in [{cd.min():.4f}, "
          f"{cd.max():.4f}]")
    assert cl.min() > 0.0
    assert cd.min() < 0.0
    assert np.mean(cd < 0.0) < 0.9  # thrust only in part of the stroke


def dominant_frequency(t, y, pad=16):
    """Peak of the Hann-windowed, zero-padded spectrum of y - mean(y) [Hz]."""
    y = (y - y.mean()) * np.hanning(y.size)
    n = pad * y.size
    f = np.fft.rfftfreq(n, t[1] - t[0])
    return float(f[np.argmax(np.abs(np.fft.rfft(y, n)))])


def test_tandem_canard_main_wing_follows_canard():
    d = run_recorded("tandem_canard")
    iso = run_recorded("swept_wing", ["engine.vehicle.surfaces.wing.n_span=40",
                                      "engine.wake.shed_starting=true", "run.steps=40"])
    t, cl = d["t"], d["aero/wing/CL"]
    late = t > 0.08
    f = dominant_frequency(t[late], cl[late])
    eta = d["aero/wing/eta_span"][-1]
    span = d["aero/wing/cl_span"][late]
    std_in = span[:, np.abs(eta) < 0.3].std(axis=0).mean()
    std_out = span[:, np.abs(eta) > 0.7].std(axis=0).mean()
    k = 8  # 20 ms: the canard wake needs ~28 ms to cross the 1.37 m gap at 49.7 m/s
    print(f"tandem: wing CL at 20 ms {cl[k]:.4f} (isolated {iso['aero/CL'][k]:.4f}); dominant "
          f"frequency {f:.2f} Hz (canard {157 / 2 / np.pi:.2f}); sectional cl std inboard "
          f"{std_in:.4f}, outboard {std_out:.4f}; CL range late [{cl[late].min():.4f}, "
          f"{cl[late].max():.4f}]")
    # before the canard's wake arrives the wing behaves as the isolated wing (same start)
    assert cl[k] == pytest.approx(iso["aero/CL"][k], rel=0.02)
    assert f == pytest.approx(157.0 / (2 * np.pi), rel=0.05)
    assert std_in > 2.0 * std_out
