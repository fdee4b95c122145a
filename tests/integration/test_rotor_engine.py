"""Rotors in the engine: blade-element loads, conventions, sense, index angle, bad input.

References:
- blade-element theory without induction (closed form, written out in the test): with the
  particle field empty (first step, no starting vortex) and the lattice's own induction off
  (``engine.lattice.polar_induction: false``), every element sees the axial inflow V and the
  blade speed Ω r, so ``φ = atan2(V, Ω r)``, ``α = θ - φ``, ``Γ = ½ c W cl(α)``,
  ``dT = (ρ Γ W cos φ - ½ ρ W² c cd sin φ) Δr``, ``dQ = (ρ Γ W sin φ + ½ ρ W² c cd cos φ) r Δr``
  (W² = V² + (Ω r)²); the blade's sweep and height put its quarter-chord (bound) line on the
  blade axis, so the element's radius is r; the engine must reproduce it to 1e-9 relative:
  round-off (the test polar is reproduced exactly by the engine's table, and without induction
  one Newton step solves it exactly);
- the propeller-convention coefficients from T and Q by hand (CT = T/(ρ n² D⁴), ...);
- symmetry: a CW and a CCW rotor are mirror images, so thrust, torque and the spanwise loads
  are equal and the reaction moment about the axis changes sign.
"""

from __future__ import annotations

import numpy as np
import pytest

import vortexhub as vh

RHO = 1.2
RPM = 6000.0
V_AXIAL = 8.0
R_TIP, R_HUB = 0.15, 0.02
N_EL = 12


def _polar_csv(path):
    """cl = 0.3 + 2π α, cd = 0.012 + 0.05 |α| (α in rad), every 0.5° over -20..20°: piecewise
    linear with its nodes on the engine's 0.25° table grid, so the table reproduces it."""
    a = np.arange(-20.0, 20.5, 0.5)
    ar = np.radians(a)
    rows = ["alpha,cl,cd,cm"] + [f"{x:.6f},{0.3 + 2 * np.pi * y:.12f},"
                                 f"{0.012 + 0.05 * abs(y):.12f},-0.05"
                                 for x, y in zip(a, ar, strict=True)]
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(rows) + "\n")
    return path


def _le_tables():
    """LE offsets that put the quarter-chord line on the blade axis: sweep y/R = c/4 cos θ / R
    ahead and height z/R = c/4 sin θ / R up.

    The chord c/R = 0.2 - 0.1 x and twist 30 - 18 x deg are linear in x = r/R (the tables
    below); the sweep is tabulated at the element edges (uniform spacing), through which the
    rotor's interpolating spline (``spline: {s: 0}``) passes exactly."""
    x = (R_HUB + (R_TIP - R_HUB) * np.arange(N_EL + 1) / N_EL) / R_TIP
    c, th = 0.2 - 0.1 * x, np.radians(30.0 - 18.0 * x)
    sweep = [[float(a), float(b)] for a, b in zip(x, c / 4 * np.cos(th), strict=True)]
    height = [[float(a), float(b)] for a, b in zip(x, c / 4 * np.sin(th), strict=True)]
    return sweep, height


def _scenario(tmp_path, *, sense="CW", index_deg=0.0, induction=False, steps=1):
    polar = _polar_csv(tmp_path / "polar.csv")
    return {
        "case": "rotor_bet",
        "run": {"name": "rotor_bet", "dt": 1e-4, "steps": steps},
        "engine": {
            "rho": RHO,
            "state": {"v_N": [V_AXIAL, 0.0, 0.0]},
            "lattice": {"polar_induction": induction},
            "wake": {"shed_starting": False},
            "vehicle": {
                "rotors": {"prop": {
                    "r_tip": R_TIP, "r_hub": R_HUB, "n_blades": 2,
                    "chord": [[0.0, 0.2], [1.0, 0.1]], "twist_deg": [[0.0, 30.0], [1.0, 12.0]],
                    "sweep": _le_tables()[0], "height": _le_tables()[1],
                    "spline": {"s": 0.0},
                    "airfoils": [[0.0, str(polar)], [1.0, str(polar)]],
                    "n_elements": N_EL, "sense": sense, "axis_B": [1.0, 0.0, 0.0],
                    "index_deg": index_deg, "system": "main",
                    "corrections": {"hub_tip_loss": "none", "compressibility": "none"}}},
                "rotor_systems": {"main": {"rpm": RPM}},
            },
        },
        "plugins": {},
    }


def _first_tick(tmp_path, **kw):
    sim = vh.Simulation(vh.load_scenario(_scenario(tmp_path, **kw)), out=tmp_path / "run",
                        force=True)
    sim.step()
    values = dict(sim.values)
    engine = sim.bus.plugins["aero"]
    sim.finish()
    return values, engine


def _bet(geom):
    """Closed-form blade-element theory without induction (module docstring)."""
    omega = RPM * 2 * np.pi / 60
    # the strip's chord line: the mean of its two node chord vectors (angle θ from the plane)
    th_n = np.radians(geom.twist_nodes_deg)
    c_n = geom.chord_nodes
    vx = -(c_n[1:] * np.sin(th_n[1:]) + c_n[:-1] * np.sin(th_n[:-1]))
    vz = c_n[1:] * np.cos(th_n[1:]) + c_n[:-1] * np.cos(th_n[:-1])
    theta = np.arctan2(-vx, vz)
    r, c, dr = geom.r_mid, geom.chord_mid, geom.dr
    vt = omega * r
    phi = np.arctan2(V_AXIAL, vt)
    w2 = V_AXIAL ** 2 + vt ** 2
    alpha = theta - phi
    cl = 0.3 + 2 * np.pi * alpha
    cd = 0.012 + 0.05 * np.abs(alpha)
    gamma = 0.5 * c * np.sqrt(w2) * cl
    dT = (RHO * gamma * np.sqrt(w2) * np.cos(phi) - 0.5 * RHO * w2 * c * cd * np.sin(phi)) * dr
    dQ = (RHO * gamma * np.sqrt(w2) * np.sin(phi) + 0.5 * RHO * w2 * c * cd * np.cos(phi)) * r * dr
    return dT, dQ, alpha


def test_blade_elements_without_induction_are_blade_element_theory(tmp_path):
    values, engine = _first_tick(tmp_path)
    geom = engine.vehicle.rotors[0].geometry
    dT, dQ, alpha = _bet(geom)
    assert np.all(np.abs(np.degrees(alpha)) < 20.0)  # inside the polar's table
    T, Q = 2 * dT.sum(), 2 * dQ.sum()
    assert float(values["aero/prop/thrust"]) == pytest.approx(T, rel=1e-9)
    assert float(values["aero/prop/torque"]) == pytest.approx(Q, rel=1e-9)
    np.testing.assert_allclose(values["aero/prop/np_span"], dT / geom.dr, rtol=1e-9)
    # the coefficients from the engine's own T and Q, by hand (exact)
    T, Q = float(values["aero/prop/thrust"]), float(values["aero/prop/torque"])
    np.testing.assert_allclose(values["aero/prop/thrust_blades"], [T / 2, T / 2], rtol=1e-12)
    n, D = RPM / 60, 2 * R_TIP
    assert float(values["aero/prop/CT"]) == pytest.approx(T / (RHO * n ** 2 * D ** 4), rel=1e-9)
    assert float(values["aero/prop/CQ"]) == pytest.approx(Q / (RHO * n ** 2 * D ** 5), rel=1e-9)
    P = Q * RPM * 2 * np.pi / 60
    cp = P / (RHO * n ** 3 * D ** 5)
    assert float(values["aero/prop/CP"]) == pytest.approx(cp, rel=1e-9)
    assert float(values["aero/prop/power"]) == pytest.approx(P, rel=1e-9)
    J = V_AXIAL / (n * D)
    assert float(values["aero/prop/J"]) == pytest.approx(J, rel=1e-12)
    assert float(values["aero/prop/eta"]) == pytest.approx(J * values["aero/prop/CT"] / cp,
                                                          rel=1e-9)
    # the rotor's loads are the vehicle's: thrust along +x_B, the reaction torque about -x_B
    # for a CW rotor (seen from behind it turns about +x_B, the air pushes back)
    assert values["aero/force_B"][0] == pytest.approx(T, rel=1e-9)
    assert values["aero/moment_B"][0] == pytest.approx(-Q, rel=1e-9)


def test_cw_and_ccw_rotors_are_mirror_images(tmp_path):
    cw, _ = _first_tick(tmp_path / "cw", sense="CW", induction=True)
    ccw, _ = _first_tick(tmp_path / "ccw", sense="CCW", induction=True)
    for key in ("thrust", "torque", "CT", "CQ"):
        assert float(ccw[f"aero/prop/{key}"]) == pytest.approx(float(cw[f"aero/prop/{key}"]),
                                                                rel=1e-9)
    np.testing.assert_allclose(ccw["aero/prop/np_span"], cw["aero/prop/np_span"], rtol=1e-9)
    np.testing.assert_allclose(ccw["aero/prop/tp_span"], cw["aero/prop/tp_span"], rtol=1e-9)
    assert cw["aero/moment_B"][0] < 0 < ccw["aero/moment_B"][0]
    assert ccw["aero/moment_B"][0] == pytest.approx(-cw["aero/moment_B"][0], rel=1e-9)


def test_index_angle_turns_the_blades_about_the_axis(tmp_path):
    base, _ = _first_tick(tmp_path / "a", index_deg=0.0)
    turned, _ = _first_tick(tmp_path / "b", index_deg=90.0)
    lines0 = np.asarray(base["aero/lifting_lines_N"])
    lines90 = np.asarray(turned["aero/lifting_lines_N"])
    # blade 0 of the first lies along the hub frame's y_H (= y_B for axis +x_B); turned by
    # 90 deg CW about +x it lies along z_B: the x coordinates stay, (y, z) -> (-z... ) rotate
    y0 = lines0[:N_EL, :, 1]
    z90 = lines90[:N_EL, :, 2]
    np.testing.assert_allclose(z90, y0, atol=1e-12)
    assert float(turned["aero/prop/thrust"]) == pytest.approx(float(base["aero/prop/thrust"]),
                                                               rel=1e-9)
    assert float(turned["aero/prop/azimuth"]) == 0.0


def test_azimuth_grows_with_the_rpm(tmp_path):
    sim = vh.Simulation(vh.load_scenario(_scenario(tmp_path, steps=3)), out=tmp_path / "r",
                        force=True)
    psi = []
    for _ in range(3):
        sim.step()
        psi.append(float(sim.values["aero/prop/azimuth"]))
    sim.finish()
    step = RPM * 2 * np.pi / 60 * 1e-4
    np.testing.assert_allclose(np.diff(psi), [step, step], rtol=1e-12)


@pytest.mark.parametrize("key, value, words", [
    ("engine.vehicle.rotor_systems.main.rpm", ".nan", "rpm"),
    ("engine.vehicle.rotors.prop.system", "other", "rotor_systems"),
    ("engine.vehicle.rotors.prop.chord", "[[0.0, 0.2], [1.0, -0.1]]", "chord"),
    ("engine.vehicle.rotors.prop.file", "missing_rotor.csv", "missing_rotor.csv"),
])
def test_bad_rotor_input_is_a_config_error_naming_the_key(tmp_path, key, value, words):
    sc = _scenario(tmp_path)
    with pytest.raises(vh.ConfigError) as err:
        vh.check(sc, [f"{key}={value}"]) if not key.endswith(".file") else \
            vh.check(sc, [f"{key}={value}", "engine.vehicle.rotors.prop.r_tip=null"])
    text = str(err.value)
    assert words in text
    assert key.split(".")[-1] in text


def test_a_tilting_system_carries_its_rotor(tmp_path):
    """A rotor in a tilting system turned 90° nose-up about +y_B: its thrust axis +x_B
    becomes -z_B (up), so the same thrust appears on -z_B instead of +x_B; the inflow along
    the axis is then 0 (the vehicle still flies along x_N), so only the sign pattern and the
    direction are checked here, against the untilted rotor in hover-like inflow."""
    sc = _scenario(tmp_path, induction=True)
    sc["engine"]["state"]["v_N"] = [0.0, 0.0, 0.0]
    sc["engine"]["vehicle"]["tilting"] = {"mount": {"surfaces": ["prop"],
                                                    "hinge_axis_B": [0.0, 1.0, 0.0],
                                                    "offset_deg": 90.0}}
    sim = vh.Simulation(vh.load_scenario(sc), out=tmp_path / "tilt", force=True)
    sim.step()
    tilted = dict(sim.values)
    sim.finish()
    sc["engine"]["vehicle"].pop("tilting")
    sim = vh.Simulation(vh.load_scenario(sc), out=tmp_path / "flat", force=True)
    sim.step()
    flat = dict(sim.values)
    sim.finish()
    T = float(flat["aero/prop/thrust"])
    assert T > 0
    assert float(tilted["aero/prop/thrust"]) == pytest.approx(T, rel=1e-9)
    np.testing.assert_allclose(flat["aero/force_B"], [T, 0.0, 0.0], atol=1e-9 * T)
    np.testing.assert_allclose(tilted["aero/force_B"], [0.0, 0.0, -T], atol=1e-9 * T)


def test_advance_ratio_sets_the_flight_speed(tmp_path):
    """J = V/(n D): the default state flies at J n D along v_N's direction; the rotor's J
    figure returns the configured value (hand: n = 100 rev/s, D = 0.3 m)."""
    sc = _scenario(tmp_path)
    sc["engine"]["state"]["advance_ratio"] = 0.5
    s = vh.load_scenario(sc)
    np.testing.assert_allclose(s.engine.flight_velocity_N(), [0.5 * 100.0 * 0.3, 0.0, 0.0])
    sim = vh.Simulation(s, out=tmp_path / "j", force=True)
    sim.step()
    assert float(sim.values["aero/prop/J"]) == pytest.approx(0.5, rel=1e-12)
    sim.finish()
    sc["engine"]["vehicle"]["rotor_systems"]["main"]["rpm"] = "3000 + 10*t"
    with pytest.raises(vh.ConfigError, match="state.advance_ratio needs vehicle.rotor_systems"
                                             r".main.rpm: it is a 'expr' function"):
        vh.load_scenario(sc)


def test_a_plugin_drives_the_rotor_speed(tmp_path):
    """A rotor system without an rpm of its own: check refuses the scenario until a plugin
    publishes vehicle/rpm/main; with the prescribed plugin's rpm ramp the engine turns the
    rotor at that speed (azimuth step = 2π rpm/60 dt, by hand)."""
    sc = _scenario(tmp_path, steps=3)
    sc["engine"]["vehicle"]["rotor_systems"]["main"] = {}
    with pytest.raises(vh.ConfigError, match="input 'vehicle/rpm/main' of 'aero' is not "
                                             "connected"):
        vh.check(sc)
    sc["plugins"]["kinematics"] = {"use": "prescribed", "config": {
        "velocity_N": [V_AXIAL, 0.0, 0.0],
        "rpm": {"main": {"type": "linear", "offset": 3000.0, "slope": 1.0e6}}}}
    sim = vh.Simulation(vh.load_scenario(sc), out=tmp_path / "driven", force=True)
    rpm, psi = [], []
    for _ in range(3):
        sim.step()
        rpm.append(float(sim.values["aero/prop/rpm"]))
        psi.append(float(sim.values["aero/prop/azimuth"]))
    sim.finish()
    np.testing.assert_allclose(rpm, [3000.0, 3100.0, 3200.0], rtol=1e-12)
    np.testing.assert_allclose(np.diff(psi), np.array(rpm[:2]) * 2 * np.pi / 60 * 1e-4,
                               rtol=1e-12)


def _one_tick(sc, out):
    """Values after the first tick of scenario dict ``sc``, and the engine's rotor geometry."""
    sim = vh.Simulation(vh.load_scenario(sc), out=out, force=True)
    sim.step()
    values = dict(sim.values)
    geom = sim.bus.plugins["aero"].vehicle.rotors[0].geometry
    sim.finish()
    return values, geom


def _static_collective(tmp_path, deg=3.0):
    """The first tick of the rotor with its own static ``collective_deg``."""
    sc = _scenario(tmp_path / "static")
    sc["engine"]["vehicle"]["rotors"]["prop"]["collective_deg"] = deg
    return _one_tick(sc, tmp_path / "run_static")


def test_a_rotor_system_collective_pitches_every_blade(tmp_path):
    """``rotor_systems.<s>.collective`` turns the blades about their leading edge like the
    rotor's own static ``collective_deg`` (added to the twist): the same loads to round-off
    (the blade spline interpolates, ``s: 0``, so a constant added to the twist table moves the
    spline by that constant); the static-collective rotor itself is the reference."""
    sc = _scenario(tmp_path / "system")
    sc["engine"]["vehicle"]["rotor_systems"]["main"]["collective"] = "3deg"
    by_system, _ = _one_tick(sc, tmp_path / "run_sys")
    static, geom = _static_collective(tmp_path)
    for key in ("thrust", "torque"):
        assert float(by_system[f"aero/prop/{key}"]) == pytest.approx(
            float(static[f"aero/prop/{key}"]), rel=1e-9)
    assert geom.collective_deg == 3.0
    base, _ = _first_tick(tmp_path / "base")
    assert float(by_system["aero/prop/thrust"]) > float(base["aero/prop/thrust"])


def test_a_plugin_drives_the_collective(tmp_path):
    """``vehicle/collective/<system>`` [rad] from a plugin (the prescribed plugin's
    ``collective:`` block) overrides the config's collective: 3 deg published gives the
    static 3 deg loads."""
    sc = _scenario(tmp_path)
    sc["plugins"]["pitch"] = {"use": "prescribed", "config": {
        "velocity_N": [V_AXIAL, 0.0, 0.0], "collective": {"main": "3deg"}}}
    driven, _ = _one_tick(sc, tmp_path / "driven")
    static, _ = _static_collective(tmp_path)
    assert float(driven["aero/prop/thrust"]) == pytest.approx(
        float(static["aero/prop/thrust"]), rel=1e-9)
