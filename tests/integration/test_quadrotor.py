"""The quadrotor vehicle (configs/vehicles/quadrotor.yaml): rotor loads in the vehicle loads.

References:
- rigid-body statics: a rotor in axial flow (hover, first step, no wake yet) whose blades are
  equally spaced has no net in-plane force, so its loads at the body origin are its thrust T
  along the axis at the hub, ``M = r_hub × (0, 0, -T)``, plus its aerodynamic torque Q about
  the axis, which on the body is a yaw moment opposite to the spin: ``M_z = +Q`` for a rotor
  turning CCW seen from above (its spin vector is -z_B, up) and ``-Q`` for one turning CW;
  to 1e-5 of T with one rotor spinning (the three stopped rotors' blades sit in its bound
  vortices' induced field and carry a little circulation: 2e-7 of T measured) and to
  1e-8 of T with all four at one speed (the X frame's symmetry cancels it all);
- the body drag law of :mod:`vortexhub.core.aero.body_drag` written out by hand (exact);
- the mass block: 1.2 kg in all, CG on the axis of symmetry.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

import vortexhub as vh
import vortexhub.configs

RPM = 6000.0
QUAD = Path(vortexhub.configs.__file__).parent / "vehicles" / "quadrotor.yaml"


def _scenario(rpm: dict[str, float], v_N=(0.0, 0.0, 0.0), body_drag=True):
    sc = {
        "case": "quad_loads",
        "run": {"name": "quad_loads", "dt": 2.0e-4, "steps": 1},
        "engine": {
            "rho": 1.225,
            "state": {"v_N": list(v_N)},
            "wake": {"shed_starting": False},
            "vehicle": {"include": str(QUAD)},
        },
        "plugins": {"kin": {"use": "prescribed",
                            "config": {"velocity_N": list(v_N), "rpm": rpm}}},
    }
    if not body_drag:
        sc["engine"]["vehicle"]["body_drag"] = None
    return sc


def _tick(tmp_path, sc):
    sim = vh.Simulation(vh.load_scenario(sc), out=tmp_path, force=True)
    sim.step()
    values = dict(sim.values)
    sim.finish()
    return values


@pytest.mark.parametrize("rotor, spin_from_above", [("r1", "CCW"), ("r2", "CCW"),
                                                    ("r3", "CW"), ("r4", "CW")])
def test_each_rotor_lifts_at_its_hub_and_its_torque_yaws_the_body_against_its_spin(
        tmp_path, rotor, spin_from_above):
    k = int(rotor[1])
    rpm = {f"m{i}": (RPM if i == k else 0.0) for i in range(1, 5)}
    v = _tick(tmp_path, _scenario(rpm))
    T, Q = float(v[f"aero/{rotor}/thrust"]), float(v[f"aero/{rotor}/torque"])
    assert T > 0 and Q > 0  # lifting, absorbing power
    hub = {"r1": (0.159099, 0.159099), "r2": (-0.159099, -0.159099),
           "r3": (0.159099, -0.159099), "r4": (-0.159099, 0.159099)}[rotor]
    x, y, z = hub[0], hub[1], -0.03
    F, M = np.asarray(v["aero/force_B"]), np.asarray(v["aero/moment_B"])
    np.testing.assert_allclose(F, [0.0, 0.0, -T], atol=1e-5 * T)
    yaw = Q if spin_from_above == "CCW" else -Q
    expected = np.cross([x, y, z], [0.0, 0.0, -T]) + np.array([0.0, 0.0, yaw])
    np.testing.assert_allclose(M, expected, atol=1e-5 * T)
    assert np.sign(M[2]) == np.sign(yaw) and abs(M[2] - yaw) < 1e-3 * Q


def test_four_rotors_at_one_speed_cancel_every_moment(tmp_path):
    v = _tick(tmp_path, _scenario({f"m{i}": RPM for i in range(1, 5)}))
    T = sum(float(v[f"aero/r{i}/thrust"]) for i in range(1, 5))
    np.testing.assert_allclose(np.asarray(v["aero/force_B"]), [0.0, 0.0, -T], atol=1e-8 * T)
    np.testing.assert_allclose(np.asarray(v["aero/moment_B"]), 0.0, atol=1e-8 * T)


def test_body_drag_is_added_to_the_vehicle_loads(tmp_path):
    """Forward flight at 5 m/s with the rotors at rest: the loads with and without the body's
    drag differ by -1/2 rho |V| (C_D A)_x V_x along x exactly."""
    rpm = {f"m{i}": 0.0 for i in range(1, 5)}
    with_body = _tick(tmp_path / "a", _scenario(rpm, v_N=(5.0, 0.0, 0.0)))
    without = _tick(tmp_path / "b", _scenario(rpm, v_N=(5.0, 0.0, 0.0), body_drag=False))
    dF = np.asarray(with_body["aero/force_B"]) - np.asarray(without["aero/force_B"])
    np.testing.assert_allclose(dF, [-0.5 * 1.225 * 5.0 * 0.012 * 5.0, 0.0, 0.0], rtol=1e-12,
                               atol=1e-14)
    dM = np.asarray(with_body["aero/moment_B"]) - np.asarray(without["aero/moment_B"])
    np.testing.assert_allclose(dM, 0.0, atol=1e-14)  # the drag acts at the reference point
    # and it is in the vehicle's drag coefficient: q S CD = D (reference area 0.180956 m^2)
    q_s = 0.5 * 1.225 * 5.0 ** 2 * 0.180956
    assert float(with_body["aero/CD"]) - float(without["aero/CD"]) == pytest.approx(
        0.5 * 1.225 * 5.0 * 0.012 * 5.0 / q_s, rel=1e-9)


def test_quadrotor_mass_block():
    from vortexhub.core.config.mass import MassProperties

    m = MassProperties.model_validate(yaml.safe_load(QUAD.read_text())["mass"])
    assert m.mass == pytest.approx(1.2, rel=1e-12)
    assert m.cg_B[0] == pytest.approx(0.0, abs=1e-12) and m.cg_B[1] == pytest.approx(0.0,
                                                                                     abs=1e-12)
    I = np.asarray(m.inertia_B)
    assert I[0, 0] == pytest.approx(I[1, 1], rel=1e-9) and I[2, 2] > I[0, 0]


@pytest.mark.parametrize("case", ["quadrotor_hover_step", "quadrotor_forward"])
def test_quadrotor_scenarios_close_the_loop_for_a_few_steps(tmp_path, case):
    """A few ticks of each packaged quadrotor scenario (the full runs:
    tests/validation/test_quadrotor_flight.py): JSBSim holds the vehicle, the four controller
    FMUs run on the bus, the motors publish every rotor speed the engine turns its rotors at,
    and the mixer commands
    the hover thrust: m g = 11.77 N as four equal rotor speeds."""
    sc = vh.load_scenario(case, ["run.t_end=0.004", "plugins.vtk.enabled=false"])
    sim = vh.Simulation(sc, out=tmp_path / "run", force=True)
    for _ in range(8):
        sim.step()
    v = dict(sim.values)
    sim.finish()
    assert float(v["ctrl/thrust"]) == pytest.approx(1.2 * 9.80665, rel=1e-9)
    rpm = [float(v[f"vehicle/rpm/m{i}"]) for i in range(1, 5)]
    assert rpm == pytest.approx([rpm[0]] * 4, rel=1e-9)
    # the engine steps every 2 ticks (period 2): its rotors turn at the speed of its last step,
    # one motor step older (the lag moves it by ~1e-5 per tick here)
    assert [float(v[f"aero/r{i}/rpm"]) for i in range(1, 5)] == pytest.approx(rpm, rel=1e-4)
    assert np.allclose(v["vehicle/position_N"], 0.0, atol=1e-9)  # held until release
