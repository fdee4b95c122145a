"""The quadrotor controller FMUs (quad_position, quad_attitude, quad_mixer, motor_lag), FMI 2 and 3.

Built from their C sources at test time (once per module, skipped without a C compiler) and
driven through ``adapters/fmi.py`` as the PID tests do; the closed loops run around plants
simulated here exactly (a double integrator with the command held over the step).

Tolerance of the closed-loop step responses against the continuous second-order formula: the
controllers sample the state at t_k and hold their command over [t_k, t_k + h) (zero-order
hold), which acts like a delay of h/2, so the sampled response is the continuous one shifted by
about h/2: |error| <= (h/2) max|y'| + O(h^2). The bound used is 0.75 h max|y'| (measured:
0.53 to 0.55 h max|y'|), and halving h must halve the error (first order, ratio 2 +- 5 %).
"""

import math
from pathlib import Path

import numpy as np
import pytest
from fmu_helpers import attitude_loop, second_order
from fmu_helpers import start as start_fmu

from vortexhub.adapters.fmi import FMU, read_model_info
from vortexhub.adapters.fmi_model import REAL_TYPES
from vortexhub.runner import run

VERSIONS = (2, 3)
NAMES = ("quad_position", "quad_attitude", "quad_mixer", "motor_lag")
G = 9.80665


@pytest.fixture(scope="module")
def quad(shipped_fmu):
    """The four FMUs, FMI 2 and 3, keyed ``(name, version)``; skipped without a compiler."""
    return {(n, v): shipped_fmu(n, v) for n in NAMES for v in VERSIONS}


def _allocation(arm=0.225, angle=math.pi / 4, k_t=8.13e-8, k_q=1.1e-9, dirs=(1, 1, -1, -1)):
    """The allocation matrix of docs/fmu.md: [thrust, tau_x, tau_y, tau_z] = A [T_1..T_4]."""
    lx, ly = arm * math.cos(angle), arm * math.sin(angle)
    x = np.array([lx, -lx, lx, -lx])   # 1 front-right, 2 rear-left, 3 front-left, 4 rear-right
    y = np.array([ly, -ly, -ly, ly])
    return np.array([np.ones(4), -y, x, np.array(dirs) * k_q / k_t])


# ------------------------------------------------------------------ the model descriptions


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("name", NAMES)
def test_parameter_starts_are_the_c_defaults(quad, name, version):
    # The template's start values and the C model's defaults are written twice; they must agree
    # (exactly: both are decimal literals of the same doubles).
    info = read_model_info(quad[name, version])
    params = {n: v for n, v in info.variables.items() if v.causality == "parameter"}
    reals = [n for n, v in params.items() if v.type in REAL_TYPES]
    ints = [n for n in params if n not in reals]
    with FMU(quad[name, version], "defaults") as fmu:
        start_fmu(fmu)
        got = dict(zip(reals, fmu.get_real(reals), strict=True))
        got.update(zip(ints, fmu.get_integer(ints), strict=True) if ints else {})
        fmu.terminate()
    assert got == {n: float(params[n].start) for n in params}
    assert all(v.unit for n, v in info.variables.items()
               if v.causality in ("input", "output") and v.type in REAL_TYPES)


# ------------------------------------------------------------------ mixer


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("geometry", [{}, {"arm_length": 0.3, "arm_angle": 0.6}])
def test_mixer_is_the_inverse_of_the_allocation_matrix(quad, version, geometry):
    # Reference: numpy's inverse of the documented allocation matrix. Both invert the same 4x4
    # matrix in double precision (Gauss-Jordan with pivoting vs LAPACK), so they agree to
    # round-off: 1e-12 relative on the rotor thrusts.
    a = _allocation(geometry.get("arm_length", 0.225), geometry.get("arm_angle", math.pi / 4))
    rng = np.random.default_rng(16)
    with FMU(quad["quad_mixer", version], "mixer") as fmu:
        start_fmu(fmu, geometry)
        for _ in range(20):
            u = np.array([rng.uniform(8.0, 16.0), *rng.uniform(-0.2, 0.2, 2),
                          rng.uniform(-0.02, 0.02)])
            fmu.set_real(["thrust", "tau_x", "tau_y", "tau_z"], list(u))
            rpm = np.array(fmu.get_real([f"rpm_{i}" for i in range(1, 5)]))
            thrust = np.array(fmu.get_real([f"thrust_{i}" for i in range(1, 5)]))
            expected = np.linalg.solve(a, u)
            assert fmu.get_integer(["n_saturated"]) == [0]
            np.testing.assert_allclose(thrust, expected, rtol=1e-12, atol=0)
            np.testing.assert_allclose(rpm, np.sqrt(expected / 8.13e-8), rtol=1e-12, atol=0)
            np.testing.assert_allclose(a @ thrust, u, rtol=1e-12, atol=1e-14)
        fmu.terminate()


@pytest.mark.parametrize("version", VERSIONS)
def test_mixer_saturation_clips_thrust_then_rpm(quad, version):
    # Reference: the documented law with numpy: T = A^-1 u, T_i >= 0, rpm_i = clip(sqrt(T_i /
    # k_T), rpm_min, rpm_max), thrust_i = k_T rpm_i^2 (1e-12 relative).
    limits = {"rpm_min": 1500.0, "rpm_max": 8000.0}
    a_inv = np.linalg.inv(_allocation())
    cases = [([1.0, 0.5, 0.0, 0.0], 2),     # low thrust, big roll: the right pair below 0
             ([30.0, 0.0, 0.0, 0.0], 4),    # above rpm_max on every rotor
             ([8.0, 0.0, 0.0, 0.15], 2),    # big yaw right: the CW pair below 0
             ([0.5, 0.0, 0.0, 0.0], 4),     # below rpm_min on every rotor
             ([11.7, 0.1, -0.1, 0.01], 0)]  # inside the limits
    with FMU(quad["quad_mixer", version], "mixer") as fmu:
        start_fmu(fmu, limits)
        for u, n_sat in cases:
            fmu.set_real(["thrust", "tau_x", "tau_y", "tau_z"], u)
            rpm = np.array(fmu.get_real([f"rpm_{i}" for i in range(1, 5)]))
            thrust = np.array(fmu.get_real([f"thrust_{i}" for i in range(1, 5)]))
            t_alloc = a_inv @ np.array(u)
            expected = np.clip(np.sqrt(np.maximum(t_alloc, 0.0) / 8.13e-8), 1500.0, 8000.0)
            raw = np.sqrt(np.maximum(t_alloc, 0.0) / 8.13e-8)
            assert np.sum((t_alloc < 0) | (raw != expected)) == n_sat
            np.testing.assert_allclose(rpm, expected, rtol=1e-12)
            np.testing.assert_allclose(thrust, 8.13e-8 * expected**2, rtol=1e-12)
            assert fmu.get_integer(["n_saturated"]) == [n_sat], u
        fmu.terminate()


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("dirs", [(1, 1, -1, -1), (-1, -1, 1, 1)])
def test_reaction_torque_opposes_the_spin_of_each_rotor(quad, version, dirs):
    # Reference: the physics, not the mixer's matrix row. dir = +1 is CCW seen from above, an
    # angular velocity along -z_B; the air's drag torque on the rotor opposes the spin and the
    # motor's reaction on the body is opposite to the motor's torque on the rotor, so the body
    # torque of rotor i is Q_i along -(spin direction): -k_Q rpm_i^2 * dir_i * (-z_B).
    k_q = 1.1e-9
    z_b = np.array([0.0, 0.0, 1.0])
    with FMU(quad["quad_mixer", version], "mixer") as fmu:
        start_fmu(fmu, ints={f"dir_{i + 1}": d for i, d in enumerate(dirs)})
        fmu.set_real(["thrust", "tau_z"], [11.768, 0.02])   # hover thrust, yaw right (+z_B)
        rpm = np.array(fmu.get_real([f"rpm_{i}" for i in range(1, 5)]))
        fmu.terminate()
    spin = [d * -z_b for d in dirs]                       # unit angular velocity of each rotor
    torque = sum(-k_q * n**2 * s for n, s in zip(rpm, spin, strict=True))
    assert torque[2] == pytest.approx(0.02, rel=1e-12)
    # yawing right speeds up the rotors that spin CCW seen from above, slows down the others
    hover = math.sqrt(11.768 / 4 / 8.13e-8)
    for n, d in zip(rpm, dirs, strict=True):
        assert (n > hover) == (d == 1)


@pytest.mark.parametrize("version", VERSIONS)
def test_mixer_refuses_a_singular_allocation(quad, version):
    from vortexhub.adapters.fmi import FMIError

    with FMU(quad["quad_mixer", version], "mixer") as fmu, pytest.raises(FMIError) as info:
        start_fmu(fmu, ints={"dir_3": 1, "dir_4": 1})
    assert "the allocation matrix is singular" in str(info.value)


# ------------------------------------------------------------------ attitude loop


ATT = {"Ixx": 0.0114, "Iyy": 0.02, "Izz": 0.0208, "kp_roll": 100.0, "kd_roll": 14.0,
       "kp_pitch": 64.0, "kd_pitch": 8.0, "kp_yaw": 16.0, "kd_yaw": 4.0, "ki_roll": 0.0,
       "ki_pitch": 0.0, "ki_yaw": 0.0, "tau_max_x": 100.0, "tau_max_y": 100.0,
       "tau_max_z": 100.0}


@pytest.mark.parametrize("version", VERSIONS)
def test_attitude_steps_match_the_second_order_response(quad, version):
    # Reference: theta'' + kd theta' + kp theta = kp theta_sp, omega_n = sqrt(kp),
    # zeta = kd / (2 sqrt(kp)); tolerance from the module docstring. Roll +0.1 rad, pitch
    # -0.05 rad, and yaw across the +-pi cut: from -pi + 0.05 to the set point pi - 0.05 is
    # -0.1 rad the short way (the error is wrapped), so yaw goes to -pi - 0.05.
    start = (0.0, 0.0, -math.pi + 0.05)
    steps = np.array([0.1, -0.05, -0.1])
    setpoint = (0.1, -0.05, math.pi - 0.05)
    errors = []
    for h in (1e-3, 5e-4):
        t, theta, _ = attitude_loop(quad["quad_attitude", version], h, 2.0, start, setpoint, ATT)
        err = []
        for k, axis in enumerate(("roll", "pitch", "yaw")):
            kp, kd = ATT[f"kp_{axis}"], ATT[f"kd_{axis}"]
            y, dy = second_order(t, math.sqrt(kp), kd / (2 * math.sqrt(kp)))
            e = np.max(np.abs(theta[:, k] - (start[k] + steps[k] * y)))
            assert e <= 0.75 * h * np.max(np.abs(steps[k] * dy)), (axis, h)
            err.append(e)
        errors.append(err)
    np.testing.assert_allclose(np.divide(*errors), 2.0, rtol=0.05)


@pytest.mark.parametrize("version", VERSIONS)
def test_attitude_integral_removes_a_constant_disturbance_and_limits_hold(quad, version):
    # With ki the angle error under a constant disturbance torque goes to 0: 1e-6 rad after
    # 12 s, the slowest closed-loop pole (roots of s^3 + kd s^2 + kp s + ki) being -1.06 /s.
    params = {**ATT, "ki_roll": 100.0, "ki_pitch": 60.0, "kd_yaw": 8.0, "ki_yaw": 20.0,
              "int_max": 50.0}
    _, theta, _ = attitude_loop(quad["quad_attitude", version], 1e-3, 12.0, (0, 0, 0),
                              (0.1, -0.05, 0.2), params, disturbance=(0.05, -0.05, 0.01))
    np.testing.assert_allclose(theta[-1], [0.1, -0.05, 0.2], atol=1e-6)
    with FMU(quad["quad_attitude", version], "att") as fmu:
        start_fmu(fmu, {"tau_max_x": 0.3, "tau_max_z": 0.05})
        fmu.set_real(["roll_sp", "yaw_sp", "yaw"], [1.0, 3.0, -3.0])
        tau = fmu.get_real(["tau_x", "tau_y", "tau_z"])
        fmu.terminate()
    assert tau == [0.3, 0.0, -0.05]   # limited; yaw 3 -> -3 is +0.28 rad the other way round


# ------------------------------------------------------------------ altitude and position loop


def _altitude_loop(path, h, t_end, params, plant_mass, z_sp=-1.0):
    """m z'' = m g - T (NED, level): exact with T held; returns t, z and the thrust."""
    z = vz = 0.0
    zs, thrusts = [z], []
    with FMU(path, "pos") as fmu:
        start_fmu(fmu, params)
        fmu.set_real(["z_sp"], [z_sp])
        for k in range(round(t_end / h)):
            fmu.set_real(["z", "vz"], [z, vz])
            thrust, roll, pitch = fmu.get_real(["thrust", "roll_cmd", "pitch_cmd"])
            assert roll == pitch == 0.0
            a = G - thrust / plant_mass
            z, vz = z + vz * h + 0.5 * a * h * h, vz + a * h
            fmu.do_step(k * h, h)
            zs.append(z)
            thrusts.append(thrust)
        fmu.terminate()
    return np.arange(len(zs)) * h, np.array(zs), np.array(thrusts)


@pytest.mark.parametrize("version", VERSIONS)
def test_altitude_step_matches_the_second_order_response(quad, version):
    # Reference: with T = m (g - a_z) and a_z = kp_z e_z - kd_z vz, the plant gives
    # z'' + kd_z z' + kp_z z = kp_z z_sp: omega_n = 2 rad/s, zeta = 0.7 for kp 4, kd 2.8.
    # A 1 m climb (z_sp = -1 m, NED); tolerance from the module docstring.
    params = {"mass": 1.2, "kp_z": 4.0, "kd_z": 2.8, "ki_z": 0.0, "thrust_max": 100.0}
    errors = []
    for h in (1e-3, 5e-4):
        t, z, thrust = _altitude_loop(quad["quad_position", version], h, 4.0, params, 1.2)
        y, dy = second_order(t, 2.0, 0.7)
        errors.append(np.max(np.abs(z + y)))
        assert errors[-1] <= 0.75 * h * np.max(np.abs(dy))
        assert thrust[0] == pytest.approx(1.2 * (G + 4.0), rel=1e-12)   # m (g + kp_z * 1 m)
    assert errors[0] / errors[1] == pytest.approx(2.0, rel=0.05)


@pytest.mark.parametrize("version", VERSIONS)
def test_altitude_integral_takes_up_a_wrong_mass_and_thrust_limits(quad, version):
    # The controller believes 1.2 kg, the plant weighs 1.3 kg: the integral supplies the
    # missing 0.754 m/s2 (< a_int_max) and the error goes to 0: 1e-5 m after 20 s with the
    # default gains, whose slowest pole (roots of s^3 + 2.8 s^2 + 4 s + 2) is -0.86 /s.
    # The thrust is limited to [thrust_min, thrust_max].
    t, z, thrust = _altitude_loop(quad["quad_position", version], 2e-3, 20.0, {}, 1.3)
    assert abs(z[-1] + 1.0) < 1e-5
    assert thrust[-1] == pytest.approx(1.3 * G, rel=1e-5)
    _, _, thrust = _altitude_loop(quad["quad_position", version], 2e-3, 0.2,
                                  {"thrust_max": 14.0}, 1.2, z_sp=-5.0)
    assert thrust[0] == 14.0
    _, _, thrust = _altitude_loop(quad["quad_position", version], 2e-3, 0.2,
                                  {"thrust_min": 2.0}, 1.2, z_sp=5.0)
    assert thrust[0] == 2.0


@pytest.mark.parametrize("version", VERSIONS)
def test_altitude_integral_runs_only_inside_its_band(quad, version):
    # Integral separation: with the vehicle held still, the thrust changes from step to step by
    # m ki_z e_z h while |e_z| <= z_int_zone, and not at all outside the band. The down
    # velocity feed-forward enters the damping term: a_z gains kd_z vz_ff.
    m, ki, h = 1.2, 2.0, 0.01
    for e_z, grows in ((0.2, True), (0.5, False)):
        with FMU(quad["quad_position", version], "pos") as fmu:
            start_fmu(fmu, {"mass": m, "ki_z": ki, "z_int_zone": 0.3})
            fmu.set_real(["z_sp"], [e_z])
            thrust = []
            for k in range(3):
                thrust.append(fmu.get_real(["thrust"])[0])
                fmu.do_step(k * h, h)
            fmu.set_real(["vz_ff"], [0.5])
            with_ff = fmu.get_real(["thrust"])[0]
            fmu.terminate()
        step = -m * ki * e_z * h if grows else 0.0
        np.testing.assert_allclose(np.diff(thrust), step, rtol=1e-9, atol=1e-12)
        assert with_ff == pytest.approx(thrust[-1] + step - m * 2.8 * 0.5, rel=1e-12)


def _outer(r, x_sp, y_sp, yaw, v_ff):
    """The documented horizontal law at rest at the origin, z on its set point (reference)."""
    v = r["kp_xy"] * np.array([x_sp, y_sp]) + v_ff
    v *= min(1.0, r["v_xy_max"] / np.hypot(*v))
    a_n, a_e = r["kp_vxy"] * v
    a_f = math.cos(yaw) * a_n + math.sin(yaw) * a_e
    a_r = -math.sin(yaw) * a_n + math.cos(yaw) * a_e
    a_h, a_max = math.hypot(a_f, a_r), G * math.tan(r["tilt_max"])
    if a_h > a_max:
        a_f, a_r = a_f * a_max / a_h, a_r * a_max / a_h
    pitch = math.atan2(-a_f, G)
    roll = math.atan2(a_r * math.cos(pitch), G)
    return roll, pitch, r["mass"] * G / (math.cos(roll) * math.cos(pitch)), v


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize(("x_sp", "y_sp", "yaw", "v_ff", "signs"), [
    (0.5, 0.0, 0.0, (0.0, 0.0), (0, -1)),            # north ahead: nose down
    (0.0, 0.5, 0.0, (0.0, 0.0), (1, 0)),             # east to the right: roll right
    (0.5, 0.0, math.pi / 2, (0.0, 0.0), (-1, 0)),    # facing east, north to the left: roll left
    (0.0, 0.0, 0.0, (0.0, -0.4), (-1, 0)),           # feed-forward west: roll left
    (-8.0, 6.0, 0.3, (0.0, 0.0), None),              # far: velocity and tilt limits
])
def test_horizontal_set_point_gives_the_documented_attitude(quad, version, x_sp, y_sp, yaw,
                                                             v_ff, signs):
    # Reference: the law of docs/fmu.md evaluated here (1e-12); the tilt limit holds exactly.
    r = {"mass": 1.2, "kp_xy": 1.0, "v_xy_max": 3.0, "kp_vxy": 2.0, "tilt_max": 0.4}
    with FMU(quad["quad_position", version], "pos") as fmu:
        start_fmu(fmu, {k: v for k, v in r.items()})
        fmu.set_real(["x_sp", "y_sp", "yaw_sp", "vx_ff", "vy_ff"], [x_sp, y_sp, yaw, *v_ff])
        roll, pitch, yaw_cmd, thrust, vx_sp, vy_sp = fmu.get_real(
            ["roll_cmd", "pitch_cmd", "yaw_cmd", "thrust", "vx_sp", "vy_sp"])
        fmu.terminate()
    e_roll, e_pitch, e_thrust, v = _outer(r, x_sp, y_sp, yaw, np.array(v_ff))
    np.testing.assert_allclose([roll, pitch, thrust, vx_sp, vy_sp],
                               [e_roll, e_pitch, e_thrust, *v], rtol=1e-12, atol=1e-15)
    assert yaw_cmd == yaw
    if signs is None:
        assert math.hypot(vx_sp, vy_sp) == pytest.approx(3.0, rel=1e-12)
        assert math.cos(roll) * math.cos(pitch) == pytest.approx(math.cos(0.4), rel=1e-12)
    else:
        assert (np.sign(np.round(roll, 12)), np.sign(np.round(pitch, 12))) == signs


# ------------------------------------------------------------------ motor lag


@pytest.mark.parametrize("version", VERSIONS)
def test_motor_lag_is_the_exact_first_order_response(quad, version):
    # Reference: rpm(t) = cmd + (rpm_start - cmd) exp(-t / tau). The FMU's step is the exact
    # solution with the command held, so only rounding separates the two: 1e-12 of the step.
    tau, start, h = 0.05, 3000.0, 1e-3
    cmd = np.array([6000.0, 5000.0, 4000.0, 7000.0])
    with FMU(quad["motor_lag", version], "lag") as fmu:
        start_fmu(fmu, {"tau": tau, "rpm_start": start})
        rows = [fmu.get_real([f"rpm_{i}" for i in range(1, 5)])]
        fmu.set_real([f"rpm_cmd_{i}" for i in range(1, 5)], list(cmd))
        assert fmu.get_real(["rpm_1"]) == [start]   # no direct feedthrough
        for k in range(300):
            fmu.do_step(k * h, h)
            rows.append(fmu.get_real([f"rpm_{i}" for i in range(1, 5)]))
        fmu.terminate()
    t = np.arange(301)[:, None] * h
    expected = cmd + (start - cmd) * np.exp(-t / tau)
    assert np.max(np.abs(np.array(rows) - expected) / np.abs(cmd - start)) < 1e-12


# ------------------------------------------------------------------ the chain on the bus


def _chain(fmi_version):
    fmu = "vortexhub.plugins.fmu.plugin:FMUPlugin"
    euler_sp = {"shape": [3], "unit": "rad"}
    tau_b = {"shape": [3], "unit": "N*m"}
    return {
        "case": "quad_chain",
        "run": {"name": "quad_chain", "dt": 0.005, "steps": 20},
        "plugins": {
            "state": {"use": "prescribed",
                      "config": {"velocity_N": [0.0, 0.0, 0.0], "position_N0": [0.0, 0.0, -10.0]}},
            "pos": {"use": fmu, "period": 2, "config": {
                "fmu": "quad_position", "fmi_version": fmi_version, "step": 0.01,
                "parameters": {"mass": 1.2},
                "inputs": {
                    "x_sp": {"function": 0.0}, "y_sp": {"function": 0.0},
                    "z_sp": {"function": {"type": "step", "t_step": 0.05, "before": -10.0,
                                          "after": -11.0}, "signal": "ctrl/z_sp"},
                    "yaw_sp": {"function": 0.0},
                    **{k: {"signal": "vehicle/position_N", "index": i}
                       for i, k in enumerate(("x", "y", "z"))},
                    **{k: {"signal": "vehicle/v_N", "index": i}
                       for i, k in enumerate(("vx", "vy", "vz"))}},
                "outputs": {"thrust": "ctrl/thrust",
                            **{k: {"signal": "ctrl/euler_sp", "index": i, **euler_sp}
                               for i, k in enumerate(("roll_cmd", "pitch_cmd", "yaw_cmd"))}}}},
            "att": {"use": fmu, "period": 2, "config": {
                "fmu": "quad_attitude", "fmi_version": fmi_version,
                "inputs": {
                    **{k: {"signal": "ctrl/euler_sp", "index": i, **euler_sp}
                       for i, k in enumerate(("roll_sp", "pitch_sp", "yaw_sp"))},
                    **{k: {"signal": "vehicle/euler", "index": i}
                       for i, k in enumerate(("roll", "pitch", "yaw"))},
                    **{k: {"signal": "vehicle/omega_B", "index": i}
                       for i, k in enumerate("pqr")}},
                "outputs": {k: {"signal": "ctrl/tau_B", "index": i, **tau_b}
                            for i, k in enumerate(("tau_x", "tau_y", "tau_z"))}}},
            "mixer": {"use": fmu, "config": {
                "fmu": "quad_mixer", "fmi_version": fmi_version,
                "inputs": {"thrust": "ctrl/thrust",
                           **{k: {"signal": "ctrl/tau_B", "index": i, **tau_b}
                              for i, k in enumerate(("tau_x", "tau_y", "tau_z"))}},
                "outputs": {f"rpm_{i}": f"ctrl/rpm_cmd/m{i}" for i in range(1, 5)}}},
            "lag": {"use": fmu, "config": {
                "fmu": "motor_lag", "fmi_version": fmi_version,
                "parameters": {"tau": 0.02, "rpm_start": 6000.0},
                "inputs": {f"rpm_cmd_{i}": f"ctrl/rpm_cmd/m{i}" for i in range(1, 5)},
                "outputs": {f"rpm_{i}": f"vehicle/rpm/m{i}" for i in range(1, 5)}}},
        }}


@pytest.mark.parametrize("version", VERSIONS)
def test_the_four_fmus_chained_on_the_bus(quad, version, monkeypatch, tmp_path):
    # A vehicle held at rest 10 m up; the altitude set point steps 1 m up at 0.05 s. Before the
    # step: hover thrust m g and level set points, so every rotor at the hover rpm
    # sqrt(m g / 4 / k_T) = 6014 rpm; after it: more thrust (1.2 (g + kp_z) N = 16.6 N), equal
    # on the four rotors, and the lagged rpm rises towards the new command.
    monkeypatch.setenv("VORTEXHUB_FMU_CACHE", str(quad["quad_mixer", 2].parent))
    rows = []
    result = run(_chain(version), out=tmp_path / "run",
                 progress=lambda tick, t_ns, values: rows.append(
                     {k: np.array(v, copy=True) for k, v in values.items()}))
    assert result.report.status.name == "OK" and len(rows) == 21
    hover = math.sqrt(1.2 * G / 4 / 8.13e-8)
    before, after, last = rows[9], rows[11], rows[-1]
    assert before["ctrl/thrust"] == pytest.approx(1.2 * G, rel=1e-12)
    np.testing.assert_allclose(before["ctrl/euler_sp"], 0.0, atol=1e-15)
    np.testing.assert_allclose(before["ctrl/tau_B"], 0.0, atol=1e-15)
    for i in range(1, 5):
        assert before[f"ctrl/rpm_cmd/m{i}"] == pytest.approx(hover, rel=1e-12)
    assert after["ctrl/z_sp"] == -11.0
    assert after["ctrl/thrust"] == pytest.approx(1.2 * (G + 4.0), rel=1e-12)
    climb = math.sqrt(1.2 * (G + 4.0) / 4 / 8.13e-8)
    rpm = [float(last[f"vehicle/rpm/m{i}"]) for i in range(1, 5)]
    assert max(rpm) - min(rpm) < 1e-9 * climb and 6000.0 < rpm[0] < climb


def test_the_quadrotor_vehicle_matches_the_mixer_convention():
    # configs/vehicles/quadrotor.yaml against the mixer's defaults: rotor r<i> (system m<i>) at
    # the mixer's (x_i, y_i), thrusting along -z_B, and spinning as dir_i says (the engine's
    # sense: CW = angular velocity along axis_B, so dir_i (-z_B) = sense_sign axis_B).
    import yaml

    path = Path(__file__).resolve().parents[2] / "configs" / "vehicles" / "quadrotor.yaml"
    rotors = yaml.safe_load(path.read_text())["rotors"]
    lx = ly = 0.225 * math.sin(math.pi / 4)
    xy = {1: (lx, ly), 2: (-lx, -ly), 3: (lx, -ly), 4: (-lx, ly)}
    for i, d in zip(range(1, 5), (1, 1, -1, -1), strict=True):
        rotor = rotors[f"r{i}"]
        assert rotor["system"] == f"m{i}"
        np.testing.assert_allclose(rotor["position_B"][:2], xy[i], atol=1e-6)
        np.testing.assert_array_equal(rotor["axis_B"], [0.0, 0.0, -1.0])
        sense = 1 if rotor["sense"] == "CW" else -1
        np.testing.assert_array_equal(sense * np.array(rotor["axis_B"]), [0.0, 0.0, -d])


def _fly(quad, plant_mass, h=0.01, t_end=12.0, substeps=5):
    """The four FMUs (FMI 2, defaults) around a rigid quadrotor: k_T rpm^2 thrust, k_Q rpm^2
    reaction, the inertia of quadrotor.yaml, no aerodynamics. Climb 1 m at 1 s, 2 m east at
    5 s. Returns rows (t, position_N, rpm_1..4)."""
    k_t, tau_m, inertia = 8.13e-8, 0.05, np.diag([0.0114, 0.0114, 0.0208])
    a = _allocation()
    fmus = {n: FMU(quad[n, 2], n) for n in NAMES}
    for n, f in fmus.items():
        lag_start = {"rpm_start": math.sqrt(plant_mass * G / 4 / k_t)}
        start_fmu(f, lag_start if n == "motor_lag" else None)
    pos, att, mix, lag = (fmus[n] for n in NAMES)
    p, v, c_nb, w = np.zeros(3), np.zeros(3), np.eye(3), np.zeros(3)
    rows = []
    for k in range(round(t_end / h)):
        t = k * h
        euler = (math.atan2(c_nb[2, 1], c_nb[2, 2]), -math.asin(c_nb[2, 0]),
                 math.atan2(c_nb[1, 0], c_nb[0, 0]))
        pos.set_real(["y_sp", "z_sp", "x", "y", "z", "vx", "vy", "vz"],
                     [2.0 if t >= 5.0 else 0.0, -1.0 if t >= 1.0 else 0.0, *p, *v])
        thrust, *sp = pos.get_real(["thrust", "roll_cmd", "pitch_cmd", "yaw_cmd"])
        att.set_real(["roll_sp", "pitch_sp", "yaw_sp", "roll", "pitch", "yaw", "p", "q", "r"],
                     [*sp, *euler, *w])
        mix.set_real(["thrust", "tau_x", "tau_y", "tau_z"],
                     [thrust, *att.get_real(["tau_x", "tau_y", "tau_z"])])
        cmd = np.array(mix.get_real([f"rpm_{i}" for i in range(1, 5)]))
        rpm0 = np.array(lag.get_real([f"rpm_{i}" for i in range(1, 5)]))
        lag.set_real([f"rpm_cmd_{i}" for i in range(1, 5)], list(cmd))
        dt = h / substeps
        for s in range(substeps):   # the motors' exact lag inside the step, midpoint rpm
            rpm = cmd + (rpm0 - cmd) * math.exp(-(s + 0.5) * dt / tau_m)
            u = a @ (k_t * rpm**2)   # thrust and body torques (the mixer's own model)
            acc = c_nb @ np.array([0.0, 0.0, -u[0]]) / plant_mass + np.array([0.0, 0.0, G])
            w_dot = np.linalg.solve(inertia, u[1:] - np.cross(w, inertia @ w))
            p, v, w = p + v * dt + 0.5 * acc * dt * dt, v + acc * dt, w + w_dot * dt
            angle = np.linalg.norm(w) * dt + 1e-300   # exact rotation over dt (Rodrigues)
            kx = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]]) * dt / angle
            c_nb = c_nb @ (np.eye(3) + math.sin(angle) * kx + (1 - math.cos(angle)) * kx @ kx)
        for f in fmus.values():
            f.do_step(t, h)
        rows.append([t + h, *p, *rpm])
    for f in fmus.values():
        f.terminate()
        f.free()
    return np.array(rows)


@pytest.mark.parametrize("plant_mass", [1.2, 1.26])
def test_the_cascade_flies_a_rigid_quadrotor_through_its_steps(quad, plant_mass):
    # The figures of docs/fmu.md (defaults; measured: 7.2 % climb overshoot, |z + 1| 0.7 cm at
    # 5 s, y 1.979 m at 8 s, 2.1 cm altitude excursion during the lateral step, end errors
    # 1e-4 m). Bounds: those with a margin; a plant 5 % heavier than the controller's mass
    # still ends on the set points (the integral).
    rows = _fly(quad, plant_mass)
    t, x, y, z, rpm = rows[:, 0], rows[:, 1], rows[:, 2], rows[:, 3], rows[:, 4:]
    late = t >= 5.0
    assert abs(z[-1] + 1.0) < 1e-3 and abs(y[-1] - 2.0) < 1e-3 and np.max(np.abs(x)) < 1e-9
    assert 0.0 < rpm.min() and rpm.max() < 9000.0                # no rotor saturated
    assert y[late].max() < 2.01 and abs(y[np.searchsorted(t, 8.0)] - 2.0) < 0.03
    if plant_mass == 1.2:
        assert -z[t < 5.0].min() < 1.1 and abs(z[np.searchsorted(t, 5.0)] + 1.0) < 0.01
        assert np.max(np.abs(z[late] + 1.0)) < 0.025
