# The Weber & Brebner wing pitching about its nose, theta(t) = 4.2 deg + 1.4 deg sin(157 t),
# five cycles (period 40 ms, reduced frequency k = omega c / 2V = 0.79), V = 49.7 m/s through
# still air. "The nose" is the leading edge of the mean aerodynamic chord (at mid-semispan,
# 0.622 m behind the root leading edge for 45 deg of sweep): the body origin, about which the
# prescribed attitude turns, is put there. Pitching about the root apex instead would swing the
# tips (1.6 m further aft) through +-7 deg of plunge-induced incidence, and the lift through
# zero.
# Expected: CL stays positive throughout while CD turns negative (thrust) in part of every
# stroke (tests/validation/test_wing_scenarios.py, tests/integration/...short.py).
case: heaving_wing
description: swept wing pitching 1.4 deg about its nose at 157 rad/s on top of 4.2 deg
run: {name: heaving_wing, dt: 0.0025, t_end: 0.2}
engine:
  rho: 0.93
  vehicle:
    include: vehicles/weber_wing.yaml
    surfaces: {wing: {n_span: 40, position_B: [0.6223, 0.0, 0.0]}}
  wake: {p_per_step: 1, overlap: 2.0}
  particles_every: 10           # [ticks] aero/particles: the MCAP logs each field
  vpm: {integrator: rk3, relaxation: pedrizzetti}
plugins:
  kinematics:
    use: prescribed
    config:
      velocity_N: [49.7, 0.0, 0.0]
      pitch: {type: sine, amplitude: 1.4deg, omega: 157, offset: 4.2deg}
  monitor: {use: monitors}
