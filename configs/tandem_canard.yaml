# Tandem: the swept wing 0.75 span behind a half-span canard pitching 2.1 deg sin(157 t)
# (zero mean incidence), V = 49.7 m/s, wing at 4.2 deg. Expected: the main wing's CL first
# converges to the isolated value, then oscillates at the canard's frequency (25 Hz) once the
# canard's wake arrives; the inboard sectional lift alternates while the outboard part
# (2y/b > 0.7) stays nearly constant (tests/validation/test_wing_scenarios.py).
case: tandem_canard
description: swept wing behind a pitching canard of half its span
run: {name: tandem_canard, dt: 0.0025, t_end: 0.25}
engine:
  rho: 0.93
  vehicle: {include: vehicles/tandem_canard.yaml}
  wake: {p_per_step: 1, overlap: 2.0}
  particles_every: 10           # [ticks] aero/particles: the MCAP logs each field
  vpm: {integrator: rk3, relaxation: pedrizzetti}
plugins:
  kinematics:
    use: prescribed
    config:
      velocity_N: [49.7, 0.0, 0.0]
      pitch: 4.2deg
      tilt: {canard: {type: sine, amplitude: 2.1deg, omega: 157}}
  monitor:
    use: monitors
    config:                  # figures wing/CL_dominant_hz, canard/CL_dominant_hz (157/2pi = 24.99 Hz)
      spectra: [{signal: aero/wing/CL, after: 0.04}, {signal: aero/canard/CL, after: 0.04}]
