"""Planforms by spanwise stations and the elliptic planform (core/geometry/sections.py).

References: closed-form planform geometry (a trapezoid's nodes, the area π b c0/4 and MAC
8 c0/(3π) of an ellipse, the area of a polygon inscribed in it); for the elliptic wing's
aerodynamics, Prandtl's lifting-line theory (elliptic loading, span efficiency e = 1 and
CL = 2π α AR/(AR + 2)) with the tolerances stated at each assertion.
"""

from pathlib import Path

import numpy as np
import pytest
import yaml
from pydantic import ValidationError

from vortexhub.core.aero.forces import lattice_loads
from vortexhub.core.aero.lattice import build_lattice, with_straight_wake
from vortexhub.core.config import ConfigError, load_scenario
from vortexhub.core.config.vehicle import SurfaceConfig, VehicleConfig, build_vehicle
from vortexhub.core.geometry.wing import mesh_wing
from vortexhub.core.kinematics.frames import dcm_from_euler

CONFIGS = Path(__file__).resolve().parents[2] / "configs"


def _mesh(surface: dict, name="w"):
    sc = SurfaceConfig.model_validate(surface)
    return mesh_wing(sc.geometry(name), chord_spacing=sc.chord_spacing)


def _trapezoid_as_sections(t: dict) -> dict:
    """The two stations (root, tip) of a trapezoid given by the shorthand keys."""
    s = 0.5 * t["span"]
    tan_le = np.tan(np.radians(t.get("sweep_deg", 0.0)))
    keep = {k: v for k, v in t.items() if k in ("n_span", "spacing", "n_chord", "position_B",
                                               "orientation_deg", "chord_spacing")}
    return {**keep, "sections": [
        {"y": 0.0, "chord": t["chord"], "twist_deg": t.get("twist_root_deg", 0.0)},
        {"y": s, "chord": t["chord"] * t.get("taper", 1.0),
         "twist_deg": t.get("twist_tip_deg", 0.0),
         "le_x": s * tan_le, "z_up": s * np.tan(np.radians(t.get("dihedral_deg", 0.0)))}]}


@pytest.mark.parametrize("trap", [
    {"span": 4.0, "chord": 1.0, "taper": 0.4, "sweep_deg": 30.0, "dihedral_deg": 5.0,
     "twist_root_deg": 2.0, "twist_tip_deg": -3.0, "n_span": 16, "spacing": "cosine",
     "n_chord": 3, "position_B": [0.3, 0.0, -0.1], "orientation_deg": [0.0, 2.0, 0.0]},
    yaml.safe_load((CONFIGS / "vehicles" / "weber_wing.yaml").read_text())["surfaces"]["wing"]
    | {"airfoil": None},
])
def test_sections_reproduce_the_trapezoid(trap):
    trap = {k: v for k, v in trap.items() if v is not None}
    a, b = _mesh(trap), _mesh(_trapezoid_as_sections(trap))
    # same planform, different arithmetic (stations interpolated vs the taper formula)
    assert np.allclose(b.nodes_B, a.nodes_B, rtol=0, atol=1e-12)
    assert np.allclose(b.eta_nodes, a.eta_nodes, rtol=0, atol=1e-12)
    assert np.allclose(b.chord_strip, a.chord_strip, rtol=0, atol=1e-12)
    assert b.area == pytest.approx(a.area, rel=1e-13)
    assert b.mac == pytest.approx(a.mac, rel=1e-13)


def test_stations_by_eta_equal_stations_by_y():
    by_y = {"sections": [{"y": 0.0, "chord": 1.0}, {"y": 0.6, "chord": 0.8},
                         {"y": 2.0, "chord": 0.3}], "n_span": 20}
    by_eta = {"span": 4.0, "n_span": 20, "sections": [
        {"eta": 0.0, "chord": 1.0}, {"eta": 0.3, "chord": 0.8}, {"eta": 1.0, "chord": 0.3}]}
    assert np.allclose(_mesh(by_eta).nodes_B, _mesh(by_y).nodes_B, rtol=0, atol=1e-12)


@pytest.mark.parametrize("n", [20, 40, 80])
def test_elliptic_area_and_mac(n):
    b, c0 = 8.0, 1.2
    m = _mesh({"planform": {"type": "elliptic", "span": b, "root_chord": c0}, "n_span": n})
    exact = np.pi * b * c0 / 4
    assert m.area == pytest.approx(exact, rel=1e-14)  # the planform's own (reference) area
    assert m.mac == pytest.approx(8 * c0 / (3 * np.pi), rel=1e-14)
    # the meshed panels (straight edges between node chords, cosine spacing = equal steps of
    # θ in y = b/2 cos θ) form the polygon inscribed in the ellipse at those θ: its area is
    # exactly exact * sin(π/n)/(π/n), an error of about π²/(6 n²) (0.10 % at n = 40)
    panels = float(np.sum(m.chord_strip * np.diff(m.eta_nodes)))
    assert panels == pytest.approx(exact * np.sin(np.pi / n) / (np.pi / n), rel=1e-12)
    assert 0 < 1 - panels / exact < np.pi ** 2 / (6 * n * n)
    # chord law at the nodes, zero at the tips
    y = m.eta_nodes
    lead = m.nodes_B[:, 0, 0] - m.nodes_B[:, -1, 0]
    assert lead == pytest.approx(c0 * np.sqrt(np.clip(1 - (2 * y / b) ** 2, 0, None)), abs=1e-12)
    assert lead[0] == lead[-1] == 0.0


def test_elliptic_default_spacing_is_cosine_unless_given():
    pl = {"type": "elliptic", "span": 8.0, "root_chord": 1.0}
    assert SurfaceConfig.model_validate({"planform": pl}).spacing == "cosine"
    assert SurfaceConfig.model_validate({"planform": pl, "spacing": "uniform"}).spacing \
        == "uniform"


def test_cranked_wing_has_its_kink_on_a_node_line():
    # inboard: chord 1.0 -> 0.7 over 1.05 m, unswept LE; outboard: 0.7 -> 0.3, LE swept 30°
    # and 6° dihedral. 1.05 m is not on the uniform 20-per-half grid (0.1 m), so the nearest
    # node (1.1 m) moves onto the kink.
    yk, s = 1.05, 2.5
    tan30, tan6 = np.tan(np.radians(30.0)), np.tan(np.radians(6.0))
    m = _mesh({"n_span": 40, "sections": [
        {"y": 0.0, "chord": 1.0}, {"y": yk, "chord": 0.7},
        {"y": s, "chord": 0.3, "le_x": (s - yk) * tan30, "z_up": (s - yk) * tan6}]})
    y = m.eta_nodes
    k = int(np.flatnonzero(np.isclose(y, yk, atol=0, rtol=1e-15))[0])
    assert y[-1] == s and np.all(np.diff(y) > 0)
    le_x, te_x = -m.nodes_B[:, 0, 0], -m.nodes_B[:, -1, 0]
    chord = te_x - le_x
    assert chord[k] == pytest.approx(0.7, abs=1e-12)
    slope = np.diff(le_x) / np.diff(y)
    right = slice(len(y) // 2, None)
    sl = slope[right]  # strips of the right half, root to tip
    kk = k - len(y) // 2
    assert np.allclose(sl[:kk], 0.0, atol=1e-12) and np.allclose(sl[kk:], tan30, atol=1e-12)
    dz = np.diff(-m.nodes_B[:, 0, 2]) / np.diff(y)
    assert np.allclose(dz[right][:kk], 0.0, atol=1e-12)
    assert np.allclose(dz[right][kk:], tan6, atol=1e-12)
    area = 2 * (0.5 * (1.0 + 0.7) * yk + 0.5 * (0.7 + 0.3) * (s - yk))
    assert m.area == pytest.approx(area, rel=1e-14)
    assert float(np.sum(m.chord_strip * np.diff(y))) == pytest.approx(area, rel=1e-14)


def test_spline_passes_through_the_stations_smoothly():
    st = [{"y": 0.0, "chord": 1.0, "twist_deg": 2.0}, {"y": 0.5, "chord": 0.9},
          {"y": 1.2, "chord": 0.6, "twist_deg": -1.0}, {"y": 2.0, "chord": 0.25}]
    lin = _mesh({"sections": st, "n_span": 40})
    spl = _mesh({"sections": st, "interpolation": "spline", "n_span": 400})
    c = spl.nodes_B[:, -1, 0] - spl.nodes_B[:, 0, 0]
    c = -c if c[0] < 0 else c
    y = spl.eta_nodes
    for s in st:  # through the stations (uniform grid of 0.01 m: all on nodes)
        i = int(np.argmin(np.abs(y - s["y"])))
        assert abs(y[i] - s["y"]) < 1e-12 and abs(c[i]) == pytest.approx(s["chord"], abs=2e-3)
    # no kink: the chord's second difference stays small everywhere (the linear law has
    # jumps of the slope at the stations)
    half = c[200:]
    assert np.max(np.abs(np.diff(half, 2))) < 1e-4
    assert spl.area == pytest.approx(float(np.sum(spl.chord_strip * np.diff(y))), rel=1e-5)
    assert lin.area != pytest.approx(spl.area, rel=1e-3)


@pytest.mark.parametrize(("surface", "loc", "message"), [
    ({"sections": [{"y": 0.0, "chord": 1.0}, {"y": 1.0, "chord": 0.0}]},
     ("surfaces", "wing", "sections", 1, "chord"), "greater than 0"),
    ({"sections": [{"y": 0.0, "chord": 1.0}, {"y": 1.0, "chord": float("inf")}]},
     ("surfaces", "wing", "sections", 1, "chord"), "finite"),
    ({"sections": [{"y": 0.0, "chord": 1.0}, {"y": 1.0, "chord": 1.0}, {"y": 0.5, "chord": 1}]},
     ("surfaces", "wing", "sections"),
     "station 2 (y = 0.5) is not outboard of station 1 (y = 1)"),
    ({"sections": [{"y": 0.2, "chord": 1.0}, {"y": 1.0, "chord": 1.0}]},
     ("surfaces", "wing", "sections"), "station 0 must be the root"),
    ({"sections": [{"y": 0.0, "chord": 1.0}, {"eta": 1.0, "chord": 1.0}]},
     ("surfaces", "wing", "sections"), "not both"),
    ({"sections": [{"y": 0.0, "eta": 0.0, "chord": 1.0}, {"y": 1.0, "chord": 1.0}]},
     ("surfaces", "wing", "sections", 0), "exactly one of 'y'"),
    ({"sections": [{"eta": 0.0, "chord": 1.0}, {"eta": 1.0, "chord": 1.0}]},
     ("surfaces", "wing"), "need the surface's 'span'"),
    ({"sections": [{"y": 0.0, "chord": 1.0}, {"y": 1.0, "chord": 1.0}], "taper": 0.5},
     ("surfaces", "wing"), "exclude each other: remove 'taper'"),
    ({"planform": {"type": "elliptic", "span": 8.0, "root_chord": 1.0}, "chord": 1.0},
     ("surfaces", "wing"), "exclude each other: remove 'chord'"),
    ({"planform": {"type": "elliptic", "span": 8.0, "root_chord": 1.0},
      "sections": [{"y": 0.0, "chord": 1.0}, {"y": 1.0, "chord": 1.0}]},
     ("surfaces", "wing"), "'sections' or 'planform', not both"),
    ({"planform": {"type": "rectangle", "span": 8.0, "root_chord": 1.0}},
     ("surfaces", "wing", "planform", "type"), "'elliptic'"),
    ({"taper": 0.5}, ("surfaces", "wing"), "missing 'span' and 'chord'"),
    ({"sections": [{"y": 0.0, "chord": 1.0}, {"y": 1.0, "chord": 1.0,
                                              "airfoil": {"polar": "no_such_polar.csv"}}]},
     ("surfaces", "wing", "sections", 1, "airfoil", "polar"), "no_such_polar.csv"),
    ({"sections": [{"y": 0.0, "chord": 1.0, "airfoil": {"neuralfoil": "naca0012",
                                                        "reynolds": 1e5}},
                   {"y": 1.0, "chord": 1.0, "airfoil": {"neuralfoil": "naca2412",
                                                        "reynolds": 1e5}}]},
     ("surfaces", "wing", "sections"), "one polar per surface"),
    ({"sections": [{"y": 0.0, "chord": 1.0}, {"y": 0.5, "chord": 0.05}, {"y": 0.6, "chord": 1.0},
                   {"y": 2.0, "chord": 1.0}], "interpolation": "spline"},
     ("surfaces", "wing"), "chord spline"),
    ({"sections": [{"y": 0.0, "chord": 1.0}, {"y": 0.01, "chord": 1.0}, {"y": 1.0, "chord": 1}],
      "n_span": 4}, ("surfaces", "wing"), "n_span 4 is too small"),
])
def test_bad_sections_are_refused_at_their_key(surface, loc, message):
    with pytest.raises(ValidationError) as exc:
        VehicleConfig.model_validate({"surfaces": {"wing": surface}})
    errors = [(e["loc"], e["msg"]) for e in exc.value.errors()]
    assert any(tuple(lc) == loc and message in msg for lc, msg in errors), errors


def test_scenario_errors_name_file_and_key(tmp_path):
    f = tmp_path / "bad.yaml"
    f.write_text("""
case: bad
run: {dt: 0.01, steps: 2}
engine:
  state: {v_N: [10, 0, 0]}
  vehicle:
    surfaces:
      wing:
        sections: [{y: 0.0, chord: 1.0}, {y: 1.0, chord: -0.2}]
      tail:
        planform: {type: elliptic, span: 1.0, root_chord: 0.2}
        span: 1.0
""")
    with pytest.raises(ConfigError) as exc:
        load_scenario(f)
    text = str(exc.value)
    assert "bad.yaml: engine.vehicle.surfaces.wing.sections[1].chord: must be > 0" in text
    assert "bad.yaml: engine.vehicle.surfaces.tail: with 'planform' the span is " \
           "'planform.span'" in text


def _steady_lattice(mesh, alpha_deg, V=10.0, rho=1.2):
    """Steady lattice, straight legs 1000 spans long; CL, near-field CD, sectional cl."""
    nodes = mesh.nodes_B @ dcm_from_euler([0.0, np.radians(alpha_deg), 0.0]).T
    lat = build_lattice([nodes], [mesh.name], [mesh.eta_nodes], [mesh.chord_strip], [True])
    u = np.array([-V, 0.0, 0.0])
    span = 2 * mesh.semispan
    lw = with_straight_wake(lat, u, 1000 * span)
    gamma = np.linalg.solve(lw.normalwash_matrix(), -(lat.normal @ u))
    loads = lattice_loads(lat, gamma, None, 0.0, u + lw.velocity(lat.bound_mid, gamma), rho,
                          None)
    F = loads.force.sum(0)
    q = 0.5 * rho * V * V
    cl = 2 * gamma / (V * mesh.chord_strip)  # one chordwise panel: the strip's circulation
    return -F[2] / (q * mesh.area), -F[0] / (q * mesh.area), cl


@pytest.mark.parametrize("AR", [4.0, 8.0])
def test_elliptic_wing_in_the_rigid_wake_lattice(AR):
    b, alpha = 8.0, 4.0
    c0 = 4 * b / (np.pi * AR)  # S = π b c0/4 = b²/AR
    m = _mesh({"planform": {"type": "elliptic", "span": b, "root_chord": c0}, "n_span": 80})
    CL, CD, cl = _steady_lattice(m, alpha)
    e = CL ** 2 / (np.pi * AR * CD)
    # span efficiency: lifting-line theory's elliptic wing has e = 1. The lattice's near-field
    # (Kutta-Joukowski) induced drag converges to it as 1/n: measured e = 1.064, 1.031, 1.015,
    # 1.007 (AR 8) at n = 20, 40, 80, 160 cosine elements; hence |e - 1| < 0.02 at n = 80
    assert abs(e - 1.0) < 0.02
    # lift: LLT's 2π α AR/(AR + 2) is the high-aspect-ratio limit; a lifting surface has
    # less (Jones' edge correction: CLα = 2π AR/(E AR + 2), E = semi-perimeter / span, gives
    # -2.6 % at AR 8 and -3.9 % at AR 4), and the single chordwise panel of this lattice
    # lowers it further: measured -4.4 % (AR 8) and -10.6 % (AR 4) at n = 80. Asserted: below
    # LLT, by less than 6 % (AR 8) and 12 % (AR 4)
    llt = 2 * np.pi * np.radians(alpha) * AR / (AR + 2)
    assert -(0.06 if AR == 8 else 0.12) < CL / llt - 1 < 0
    # the loading is elliptic, so cl is flat. Measured on n = 40 (strips about as wide as a
    # quarter of the root chord): max |cl/CL - 1| over |2y/b| <= 0.95 is 0.6 % (AR 4) and
    # 0.35 % (AR 8), asserted < 1 %. The outer 5 % over-lift (last strip cl/CL 2.26 and 1.89),
    # where the inscribed polygon's triangular tip panel departs from the ellipse. At n = 80
    # the inner deviation grows to 2.5 % (strips much narrower than the chord: the single
    # chordwise panel then acts as a lifting surface, not a lifting line)
    m = _mesh({"planform": {"type": "elliptic", "span": b, "root_chord": c0}, "n_span": 40})
    CL, _, cl = _steady_lattice(m, alpha)
    inner = np.abs(m.eta_strip / m.semispan) <= 0.95
    assert np.max(np.abs(cl[inner] / CL - 1)) < 0.01


def test_sections_wing_through_the_engine():
    from vortexhub.core.bus.scheduler import Bus
    from vortexhub.core.bus.time import to_ns
    from vortexhub.core.engine.node import AeroEngine
    from vortexhub.plugins.monitors.aero import AeroMonitor

    wing = {"n_span": 12, "sections": [
        {"y": 0.0, "chord": 0.5}, {"y": 0.4, "chord": 0.4},
        {"y": 1.2, "chord": 0.2, "le_x": 0.3, "twist_deg": -2.0}]}
    eng = AeroEngine("aero", {
        "rho": 1.2, "state": {"v_N": [30.0, 0.0, 0.0], "euler_deg": [0.0, 4.0, 0.0]},
        "vehicle": {"surfaces": {"wing": wing}}, "wake": {"shed_starting": False},
        "vpm": {"evaluator": {"mode": "direct"}}})
    mon = AeroMonitor("monitor", {"plots": False, "csv": False})
    Bus([eng, mon], to_ns(0.005), 6).run()
    last = mon.spanwise("wing")["last"]
    assert last["cl_span"].shape == last["eta_span"].shape == (12,)
    assert last["eta_span"] == pytest.approx(-last["eta_span"][::-1])
    assert last["cl_span"] == pytest.approx(last["cl_span"][::-1], rel=1e-6)
    assert np.all(last["cl_span"] > 0)
    mesh = eng.vehicle.surfaces[0].mesh
    assert mesh.area == pytest.approx(2 * (0.5 * 0.9 * 0.4 + 0.5 * 0.6 * 0.8))
    fig = mon.summary()
    assert 0.1 < fig["wing/CL"] < 0.4 and fig["wing/CL"] == pytest.approx(fig["CL"])
    # the whole span's load: the sectional lift integrates to the surface's CL
    y = mesh.eta_nodes
    lift = np.sum(last["cl_span"] * mesh.chord_strip * np.diff(y)) / mesh.area
    assert lift == pytest.approx(mon.history("aero/wing/CL")[-1], rel=0.02)


def test_packaged_elliptic_vehicle_builds():
    cfg = VehicleConfig.model_validate(
        yaml.safe_load((CONFIGS / "vehicles" / "elliptic_wing.yaml").read_text()),
        context={"base_dir": str(CONFIGS)})
    veh = build_vehicle(cfg)
    m = veh.surfaces[0].mesh
    assert veh.reference.area == pytest.approx(m.area)
    assert (2 * m.semispan) ** 2 / m.area == pytest.approx(8.0, rel=1e-12)  # AR 8
    assert m.n_span == 40 and np.diff(m.eta_nodes)[0] < np.diff(m.eta_nodes)[19]  # cosine
