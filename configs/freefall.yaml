# Free fall of a body with no aerodynamic surfaces (no engine: block), flown by JSBSim.
#
# Checks (tests/integration/test_jsbsim_freefall.py):
# - the altitude drop follows g t^2 / 2, with g JSBSim's gravity at the start altitude
#   (summary: fdm_g_start_mps2, freefall_drop_rel_error; |error| <= 1e-6 over 2 s);
# - the constant pure pitch moment M gives qdot = M / Iyy
#   (summary: fdm_qdot_mean_radps2 against fdm_qdot_expected_radps2 = 0.02 / 0.08).
# The flat Earth is JSBSim's sphere of radius 1e9 ft with no rotation (see docs/freeflight.md).
case: freefall
description: free fall of a bare rigid body and a pure pitch moment (JSBSim, flat Earth)
run: {name: freefall, dt: 0.001, t_end: 2.0}
plugins:
  fdm:
    use: jsbsim
    config:
      earth: flat
      mass: {mass: 1.0, principal: [0.05, 0.08, 0.10]}   # [kg], [kg m^2]
      initial: {altitude: 1000.0}                         # [m], at rest, level
      constant_moment_B: [0.0, 0.02, 0.0]                 # [N m] pure pitch moment
