"""The tilt-wing hold FMU (tiltwing_hold, plugins/fmu/sources/tiltwing_hold.c), FMI 2 and 3.

Built from its C source at test time (skipped without a C compiler) and driven through
``adapters/fmi.py``. References:

- allocation: the vertical force and pitch moment that the commanded rotor speeds and tilts
  produce, summed here from the stated effector model (rotor thrust T = kT rpm^2 along
  (cos tau, 0, -sin tau) on the hinge line, wing lift change qbar CLa_S dtau at the hinge)
  must equal what the two loops ask (``force_up_cmd``, ``moment_cmd``) to round-off wherever
  the two systems share a tilt (then the differential thrust has no vertical part);
- closed loops on the rigid plant m z'' = -F_up, Iyy theta'' = M with the effectors realised
  by the same model (hover, ki = 0): the continuous second-order step response
  y'' + kd y' + kp y = kp y_sp; tolerance as in test_quad_controllers: the zero-order hold acts
  like a delay of h/2, so |error| <= 0.75 h max|y'|, and halving h halves it (ratio 2 +- 5 %).
"""

import math

import numpy as np
import pytest
from fmu_helpers import second_order
from fmu_helpers import start as start_fmu

from vortexhub.adapters.fmi import FMU, read_model_info
from vortexhub.adapters.fmi_model import REAL_TYPES

VERSIONS = (2, 3)
MASS, IYY = 130.0, 290.0
GEOMETRY = {"x_main": -1.629, "z_main": -0.79, "x_tandem": 2.897, "z_tandem": 0.62}
KT = {"kT_hover_main": 4.03e-4, "kT_cruise_main": 8.3e-5, "kT_hover_tandem": 3.96e-4,
      "kT_cruise_tandem": 5.2e-5}
CLAS = {"CLa_S_main": 22.7, "CLa_S_tandem": 18.8}
# the laws without the actuator lags (tested on their own below)
PARAMS = {"mass": MASS, "Iyy": IYY, **GEOMETRY, **KT, **CLAS, "rpm_tau": 0.0, "tilt_tau": 0.0}


@pytest.fixture(scope="module")
def hold(shipped_fmu):
    """The FMU, FMI 2 and 3, by version; skipped without a compiler."""
    return {v: shipped_fmu("tiltwing_hold", v) for v in VERSIONS}


def _k_t(system, tilt):
    s = min(max(math.sin(tilt), 0.0), 1.0)
    hover, cruise = KT[f"kT_hover_{system}"], KT[f"kT_cruise_{system}"]
    return cruise + (hover - cruise) * s


def _effect(inputs, out):
    """Vertical force [N] (up) and pitch moment [N m] of the commands above the feed-forward,
    from the effector model of the module docstring (2 rotors per system)."""
    rho, v, pitch = inputs["rho"], inputs["airspeed"], inputs["pitch"]
    qbar = 0.5 * rho * v * v
    force = moment = 0.0
    for s in ("main", "tandem"):
        tau = inputs[f"tilt_ff_{s}"]
        k = _k_t(s, tau)
        d_thrust = 2.0 * k * (out[f"rpm_{s}"] ** 2 - inputs[f"rpm_ff_{s}"] ** 2)
        arm = GEOMETRY[f"z_{s}"] * math.cos(tau) + GEOMETRY[f"x_{s}"] * math.sin(tau)
        force += d_thrust * math.sin(tau + pitch)
        moment += d_thrust * arm
        d_lift = qbar * CLAS[f"CLa_S_{s}"] * (out[f"tilt_{s}"] - tau)
        force += d_lift
        moment += d_lift * GEOMETRY[f"x_{s}"]
    return force, moment


OUTPUTS = ["rpm_main", "rpm_tandem", "tilt_main", "tilt_tandem", "force_up_cmd", "moment_cmd"]


def _evaluate(path, inputs, params=PARAMS):
    with FMU(path, "hold") as fmu:
        start_fmu(fmu, params)
        fmu.set_real(list(inputs), list(inputs.values()))
        out = dict(zip(OUTPUTS, fmu.get_real(OUTPUTS), strict=True))
        fmu.terminate()
    return out


def _state(**own):
    base = {"z_sp": 0.0, "z": 0.0, "vz": 0.0, "pitch_sp": 0.0, "pitch": 0.0, "q": 0.0,
            "airspeed": 0.0, "rho": 1.225, "tilt_ff_main": math.pi / 2,
            "tilt_ff_tandem": math.pi / 2, "rpm_ff_main": 1000.0, "rpm_ff_tandem": 750.0}
    return {**base, **own}


@pytest.mark.parametrize("version", VERSIONS)
def test_parameter_starts_are_the_c_defaults(hold, version):
    # The template's start values and the C defaults are written twice; they must agree.
    info = read_model_info(hold[version])
    params = {n: v for n, v in info.variables.items() if v.causality == "parameter"}
    with FMU(hold[version], "defaults") as fmu:
        start_fmu(fmu, {})
        got = dict(zip(params, fmu.get_real(list(params)), strict=True))
        fmu.terminate()
    assert got == {n: float(params[n].start) for n in params}
    assert all(v.unit for n, v in info.variables.items()
               if v.causality in ("input", "output") and v.type in REAL_TYPES)


@pytest.mark.parametrize("version", VERSIONS)
def test_no_error_gives_the_feed_forward(hold, version):
    inputs = _state(airspeed=9.0, tilt_ff_main=0.7, tilt_ff_tandem=0.4, pitch=-0.05,
                    pitch_sp=-0.05, rpm_ff_main=880.0, rpm_ff_tandem=640.0)
    out = _evaluate(hold[version], inputs)
    assert out["force_up_cmd"] == 0.0 and out["moment_cmd"] == 0.0
    assert out["rpm_main"] == pytest.approx(880.0, rel=1e-12)
    assert out["rpm_tandem"] == pytest.approx(640.0, rel=1e-12)
    assert (out["tilt_main"], out["tilt_tandem"]) == (0.7, 0.4)


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("tilt, airspeed, pitch", [
    (math.pi / 2, 0.0, 0.0),      # hover: the rotors alone
    (0.8, 8.0, -0.05),            # mid transition: rotors and wings
    (0.0, 15.0, 0.02),            # cruise: mostly the wings
])
def test_allocation_gives_the_asked_force_and_moment(hold, version, tilt, airspeed, pitch):
    inputs = _state(z=0.3, vz=0.2, pitch_sp=pitch + 0.04, pitch=pitch, q=-0.1,
                    airspeed=airspeed, tilt_ff_main=tilt, tilt_ff_tandem=tilt)
    out = _evaluate(hold[version], inputs)
    force, moment = _effect(inputs, out)
    assert out["force_up_cmd"] == pytest.approx(MASS * (4.0 * 0.3 + 3.6 * 0.2), rel=1e-12)
    assert out["moment_cmd"] == pytest.approx(IYY * (16.0 * 0.04 + 6.4 * 0.1), rel=1e-12)
    assert force == pytest.approx(out["force_up_cmd"], rel=1e-9, abs=1e-9)
    assert moment == pytest.approx(out["moment_cmd"], rel=1e-9, abs=1e-9)
    if airspeed == 0.0:   # no dynamic pressure: the tilts stay on the schedule
        assert (out["tilt_main"], out["tilt_tandem"]) == (tilt, tilt)


@pytest.mark.parametrize("version", VERSIONS)
def test_limits_clip_the_rotor_speeds_and_tilts(hold, version):
    out = _evaluate(hold[version], _state(z=50.0), {**PARAMS, "rpm_max": 1200.0})
    assert out["rpm_main"] == out["rpm_tandem"] == 1200.0
    out = _evaluate(hold[version], _state(z=-50.0), {**PARAMS, "rpm_min": 200.0})
    assert out["rpm_main"] == out["rpm_tandem"] == 200.0
    # the altitude part of the tilts is scaled (not clipped apart) until the larger, the
    # main wing's, meets the authority: the ratio stays that of the moment-free split,
    # (-x_m / CLa_S_t) / (x_t / CLa_S_m)
    cruise = _state(z=20.0, airspeed=15.0, tilt_ff_main=0.0, tilt_ff_tandem=0.0)
    out = _evaluate(hold[version], cruise, {**PARAMS, "tilt_authority": 0.05})
    assert out["tilt_main"] == pytest.approx(0.05, rel=1e-12)
    ratio = (-GEOMETRY["x_main"] / CLAS["CLa_S_tandem"]) / (GEOMETRY["x_tandem"]
                                                           / CLAS["CLa_S_main"])
    assert out["tilt_tandem"] / out["tilt_main"] == pytest.approx(ratio, rel=1e-12)


def _tilt_moment(inputs, out):
    qbar = 0.5 * inputs["rho"] * inputs["airspeed"] ** 2
    return sum(qbar * CLAS[f"CLa_S_{s}"] * GEOMETRY[f"x_{s}"]
               * (out[f"tilt_{s}"] - inputs[f"tilt_ff_{s}"]) for s in ("main", "tandem"))


@pytest.mark.parametrize("version", VERSIONS)
def test_pitch_comes_first_at_the_tilt_authority(hold, version):
    # Cruise, a pitch error alone, then the same with an altitude error far beyond the tilts'
    # authority: the wings' pitch moment is the same (the altitude part is moment-free and
    # scaled down to what is left), one tilt sits at the authority.
    lim = 0.08
    params = {**PARAMS, "tilt_authority": lim}
    pitch_only = _state(pitch_sp=0.05, airspeed=15.0, tilt_ff_main=0.0, tilt_ff_tandem=0.0)
    both = {**pitch_only, "z": 30.0}
    a, b = (_evaluate(hold[version], x, params) for x in (pitch_only, both))
    assert max(abs(a["tilt_main"]), abs(a["tilt_tandem"])) < lim
    assert _tilt_moment(both, b) == pytest.approx(_tilt_moment(pitch_only, a), rel=1e-9)
    assert max(abs(b["tilt_main"]), abs(b["tilt_tandem"])) == pytest.approx(lim, rel=1e-12)


@pytest.mark.parametrize("version", VERSIONS)
def test_refuses_a_tandem_behind_the_main_wing(hold, version):
    with FMU(hold[version], "bad") as fmu:
        fmu.setup_experiment(0.0)
        fmu.enter_initialization_mode()
        fmu.set_real(["x_tandem"], [-2.0])
        with pytest.raises(Exception, match="x_tandem > x_main"):
            fmu.exit_initialization_mode()


@pytest.mark.parametrize("version", VERSIONS)
def test_actuator_lags_are_exact_first_order_responses(hold, version):
    # Inputs held, no integral: the raw corrections are constant (those of the lag-free law),
    # so each output follows ff + c (1 - exp(-t / tau)) at the communication points (1e-12).
    inputs = _state(z=0.4, pitch_sp=0.03, airspeed=10.0, tilt_ff_main=0.6,
                    tilt_ff_tandem=0.5)
    laws = {**PARAMS, "ki_z": 0.0, "ki_pitch": 0.0}
    raw = _evaluate(hold[version], inputs, laws)
    taus = {"rpm": 0.05, "tilt": 0.02}
    h = 4e-3
    with FMU(hold[version], "lagged") as fmu:
        start_fmu(fmu, {**laws, "rpm_tau": taus["rpm"], "tilt_tau": taus["tilt"]})
        fmu.set_real(list(inputs), list(inputs.values()))
        for k in range(40):
            out = dict(zip(OUTPUTS, fmu.get_real(OUTPUTS), strict=True))
            for s in ("main", "tandem"):
                for kind, ff in (("rpm", inputs[f"rpm_ff_{s}"]), ("tilt", inputs[f"tilt_ff_{s}"])):
                    name = f"{kind}_{s}"
                    want = ff + (raw[name] - ff) * (1.0 - math.exp(-k * h / taus[kind]))
                    assert out[name] == pytest.approx(want, rel=1e-12, abs=1e-12), (name, k)
            fmu.do_step(k * h, h)
        fmu.terminate()
    assert raw["rpm_main"] != inputs["rpm_ff_main"] and raw["tilt_tandem"] != 0.5


def _hover_loop(path, h, t_end, params, plant_mass=MASS, z_sp=0.0, pitch_sp=0.0):
    """m z'' = m g - (T0 + F_up) with T0 = m g the feed-forward, Iyy theta'' = M, both F_up and
    M realised from the commands (the effector model), exact with them held over the step."""
    z = vz = theta = q = 0.0
    zs, thetas = [z], [theta]
    weight_ff = MASS * 9.80665          # what the feed-forward carries
    with FMU(path, "hold") as fmu:
        start_fmu(fmu, params)
        for k in range(round(t_end / h)):
            sp = pitch_sp(k * h) if callable(pitch_sp) else pitch_sp
            inputs = _state(z_sp=z_sp, z=z, vz=vz, pitch_sp=sp, pitch=theta, q=q)
            fmu.set_real(list(inputs), list(inputs.values()))
            out = dict(zip(OUTPUTS, fmu.get_real(OUTPUTS), strict=True))
            force, moment = _effect(inputs, out)
            a = 9.80665 - (weight_ff + force) / plant_mass
            alpha = moment / IYY
            z, vz = z + vz * h + 0.5 * a * h * h, vz + a * h
            theta, q = theta + q * h + 0.5 * alpha * h * h, q + alpha * h
            fmu.do_step(k * h, h)
            zs.append(z)
            thetas.append(theta)
        fmu.terminate()
    return np.arange(len(zs)) * h, np.array(zs), np.array(thetas)


@pytest.mark.parametrize("version", VERSIONS)
def test_hover_steps_match_the_second_order_responses(hold, version):
    # Altitude: kp 4, kd 3.6 -> omega_n 2 rad/s, zeta 0.9 (a 1 m climb, z_sp = -1 m NED);
    # pitch: kp 16, kd 6.4 -> omega_n 4 rad/s, zeta 0.8 (a 0.05 rad step), at the same time:
    # in hover the two allocations do not couple.
    params = {**PARAMS, "ki_z": 0.0, "ki_pitch": 0.0}
    errors = []
    for h in (2e-3, 1e-3):
        t, z, theta = _hover_loop(hold[version], h, 4.0, params, z_sp=-1.0, pitch_sp=0.05)
        y, dy = second_order(t, 2.0, 0.9)
        yp, dyp = second_order(t, 4.0, 0.8)
        errors.append((np.max(np.abs(z + y)), np.max(np.abs(theta - 0.05 * yp))))
        assert errors[-1][0] <= 0.75 * h * np.max(np.abs(dy))
        assert errors[-1][1] <= 0.75 * h * 0.05 * np.max(np.abs(dyp))
    assert errors[0][0] / errors[1][0] == pytest.approx(2.0, rel=0.05)
    assert errors[0][1] / errors[1][1] == pytest.approx(2.0, rel=0.05)


@pytest.mark.parametrize("version", VERSIONS)
def test_altitude_integral_takes_up_a_heavier_vehicle(hold, version):
    # The plant weighs 140 kg, the feed-forward carries 130 kg: the integral supplies the
    # missing 10 g / 130 = 0.75 m/s2 (< a_int_max 3) and the altitude error goes to 0: below
    # 1e-4 m after 30 s (slowest pole of s^3 + (130/140)(3.6 s^2 + 4 s + 1): -0.35 /s).
    t, z, theta = _hover_loop(hold[version], 5e-3, 30.0, PARAMS, plant_mass=140.0)
    assert abs(z[-1]) < 1e-4
    assert np.max(np.abs(theta)) < 1e-12


@pytest.mark.parametrize("version", VERSIONS)
def test_a_moving_pitch_set_point_is_followed_with_its_rate(hold, version):
    # A ramp of 0.1 rad/s on the rigid plant, no integral. With the set point's rate in the
    # damping (setpoint_rate_weight 1) the error obeys e'' + kd e' + kp e = 0 and dies out
    # (below 2e-4 rad after 3 s: the ramp's start transient, e^(-3.2 * 3) ~ 7e-5, plus the
    # backward difference's one-step lag h * 0.1 rad/s); damping on q alone (weight 0) leaves
    # the classic lag kd / kp * rate = 0.4 * 0.1 = 0.04 rad (to 1 %).
    h = 2e-3

    def ramp(t):
        return 0.1 * t

    errors = {}
    for weight in (1.0, 0.0):
        params = {**PARAMS, "ki_z": 0.0, "ki_pitch": 0.0, "setpoint_rate_weight": weight}
        t, z, theta = _hover_loop(hold[version], h, 3.0, params, pitch_sp=ramp)
        errors[weight] = ramp(t[-1]) - theta[-1]
    assert abs(errors[1.0]) < 2e-4
    assert errors[0.0] == pytest.approx(6.4 / 16.0 * 0.1, rel=0.01)
