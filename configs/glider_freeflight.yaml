# Free flight of a small glider (configs/vehicles/glider.yaml: wing + horizontal tail,
# statically stable): JSBSim flies it under the aero engine's loads, the engine moves the
# geometry to JSBSim's state. No delay is needed on the loop: jsbsim is non-feedthrough.
#
# Release at trim. The trim was found with the engine alone in a prescribed level flight at
# the release speed (60 steps of 8 ms, same wake settings, the engine's defaults: near wake as
# filaments, shed vortex a quarter step behind the trailing edge): at 14.07 m/s Cm about the
# reference point = +0.00813 at alpha = 1.75 deg, -0.00051 at 2.0 deg, -0.00917 at 2.25 deg,
# so Cm = 0 at 1.985 deg, where CL = 0.4435 and CD = 0.02171. Hence
# gamma = -atan(CD / CL) = -2.802 deg and, with L = W cos(gamma) at rho = 1.1117 kg/m^3 (ISA,
# 1000 m) and m = 2 kg, V = 14.09 m/s; pitch = gamma + alpha. (A trim at 13 m/s gives 1.999 deg
# and CL 0.4448: the wake's step length moves it. With the near field off it was 1.875 deg.)
# Until release_time the glider flies that path unaccelerated (the hold loads cancel gravity)
# while the wake develops behind it; then it flies freely.
#
# Checks (tests/validation/test_jsbsim_glider.py): over the last second the glide is steady and
# the glide angle -gamma matches atan(CD / CL) of the engine's loads within 5 %
# (summary: glide_angle_deg, glide_angle_from_CD_CL_deg, glide_angle_rel_diff, glide_CL,
# glide_airspeed_mps).
case: glider_freeflight
description: glider released at trim into free flight (aero engine + JSBSim 6-DOF)
run: {name: glider_freeflight, dt: 0.008, t_end: 3.0}
engine:
  # no rho: the engine takes JSBSim's atmo/rho (ISA at the glider's altitude)
  vehicle: {include: vehicles/glider.yaml}
  wake: {p_per_step: 1, overlap: 2.0, max_length: 3.0}
  particles_every: 10           # [ticks] aero/particles: the MCAP logs each field
plugins:
  fdm:
    use: jsbsim
    config:
      earth: flat
      # mass properties: the mass: block of the engine's vehicle (resource vehicle/mass)
      initial: {altitude: 1000.0, airspeed: 14.09, alpha: 1.985deg, gamma: -2.802deg}
      release_time: 0.6                      # [s]
      summary_window: 1.0                    # [s] glide figures averaged over the last second
