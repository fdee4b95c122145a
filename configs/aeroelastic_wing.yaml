# Structure in the loop: a straight wing on a torsional spring (the "typical section" of
# aeroelasticity, Bisplinghoff, Ashley & Halfman, Aeroelasticity, ch. 8). The whole wing twists
# rigidly about a spanwise elastic axis at 40 % chord; its twist is the output of the torsional
# spring-mass-damper FMU (I theta'' + c theta' + k theta = M), driven by the aero engine's
# pitching moment about that axis, through an explicit one-step delay.
#
# The elastic axis lies behind the aerodynamic centre (~25 % chord), so lift twists the wing nose
# up and the twist adds lift: the static twist solves k theta = M(theta) = M0 + M_theta theta,
# theta* = M0 / (k - M_theta), finite while k > M_theta (below the divergence dynamic pressure).
# Checks (tests/validation/test_fmu_aeroelastic.py): the final twist matches theta* within 2 %,
# with M0 and M_theta from rigid runs of the same wing at two fixed twists, and k theta = M at the
# end within 2 % (summary: struct_x_final, struct_F_final); the response is damped (overshoot
# struct_x_overshoot_pct below 100 % and settled: struct_x_settling_time_s < t_end).
case: aeroelastic_wing
description: torsional spring-mass-damper FMU twisting a straight wing under its own pitching moment
run: {name: aeroelastic_wing, dt: 0.005, t_end: 1.5}
engine:
  rho: 1.225
  state: {v_N: [20.0, 0.0, 0.0], euler_deg: [0.0, 3.0, 0.0]}   # 20 m/s at 3 deg (root pitch)
  vehicle:
    name: elastic_wing
    surfaces:
      wing: {span: 2.0, chord: 0.25, n_span: 16, n_chord: 1}    # AR 8, root LE at the origin
    tilting:
      twist: {surfaces: [wing], hinge_point_B: [-0.1, 0.0, 0.0], hinge_axis_B: [0.0, 1.0, 0.0]}
    # moments about the elastic axis, 40 % chord behind the root LE (x forward): aero/moment_B[1] is the torsional load
    reference: {area: 0.5, chord: 0.25, span: 2.0, point_B: [-0.1, 0.0, 0.0]}
  wake: {p_per_step: 1, max_length: 3.0}
  particles_every: 10           # [ticks] aero/particles: the MCAP logs each field
plugins:
  struct:
    use: fmu
    config:
      fmu: smd_torsion                 # shipped: built from C on first use
      fmi_version: 3
      # I [kg m^2], c [N m s/rad], k [N m/rad]: omega_n = 20 rad/s, zeta = 0.3 (in still air)
      parameters: {m: 0.25, c: 3.0, k: 100.0}
      inputs:
        F: {signal: aero/moment_B, index: 1, unit: N*m}
      outputs:
        x: {signal: vehicle/tilt/twist, unit: rad}
        v: {signal: struct/twist_rate, unit: rad/s}
      report: [x, F]
connect:
  - {from: aero/moment_B, to: "struct:aero/moment_B", delay: 1, start: [0.0, 0.0, 0.0]}
