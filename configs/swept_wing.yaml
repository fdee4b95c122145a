# Weber & Brebner 45-degree swept wing, AR 5, alpha = 4.2 deg, V = 49.7 m/s, rho = 0.93 kg/m^3,
# the wing flying through still air: vortex lattice (100 spanwise, 4 chordwise) in a VPM wake
# (rVPM, transposed stretching, Pedrizzetti relaxation, Euler steps), 40 steps of a quarter chord,
# so the wake is 2 spans long at the end.
# Reference (Weber & Brebner 1958, Table 4B): CL = 0.238, CD = 0.005 (pressure drag, no
# friction); FLOWUnsteady (rVPM + VLM): CL 0.235, CD 0.0050.
# Steady case: the starting vortex is not shed (wake.shed_starting: false), so the wake behaves
# as if it had always been there and CL settles within ~1.5 spans of travel instead of
# creeping up as the starting vortex recedes (~1/distance^2). benchmarks/swept_wing.py also
# runs the impulsive start.
case: swept_wing
description: Weber & Brebner 45 deg swept wing at 4.2 deg, vortex lattice in a VPM wake
run: {name: swept_wing, dt: 0.0025, steps: 40}
engine:
  rho: 0.93
  state: {v_N: [49.7, 0.0, 0.0], euler_deg: [0.0, 4.2, 0.0]}
  # four chordwise panels: CL 0.2347, 0.2357, 0.2365, 0.2369 with 1, 2, 4, 8 (the lifting line
  # of one panel is 0.9 % below the chordwise-converged lift; docs/theory_wing.md)
  vehicle: {include: vehicles/weber_wing.yaml, surfaces: {wing: {n_chord: 4}}}
  wake: {p_per_step: 1, overlap: 2.0, shed_starting: false}
  # parasitic drag by simple sweep theory on the section normal to the quarter chord, induced
  # drag in the Trefftz plane: of the models tried over Weber & Brebner's sweep (2.1 ... 10.5
  # deg, `vortexhub validate weber`) the nearest to their CD (docs/theory_wing.md, "Weber &
  # Brebner sweep"; the near-field drag of the swept lattice breaks Munk's bound)
  lattice: {drag: sweep, induced_drag: trefftz}
  particles_every: 10           # [ticks] aero/particles: the MCAP logs each field
  vpm:
    # Euler steps, relaxed with the step's own ∇u, FMM 1e-3: of the integrator / relaxation /
    # evaluator variants measured at this step (benchmarks/vpm_scheme_choices.py,
    # docs/theory_fast.md "Scheme choices") the cheapest with CL within 0.1 % of the
    # reference (RK3, relaxation with a fresh ∇u, direct sum): CL 0.23649 against 0.23651, at
    # 0.11 of its CPU time; relaxing every 2nd step instead costs 0.33 % of CL
    integrator: euler
    relaxation: pedrizzetti
    relax_gradient: last_stage
    # auto: FMM above the measured crossover; precision auto = float32 FMM near field here
    evaluator: {mode: auto, accuracy: 1.0e-3, precision: auto}
plugins:
  monitor:
    use: monitors
    config:
      reference:    # Weber & Brebner Table 3 at the case's alpha -> figure wing/cl_span_rms
        - {surface: wing, quantity: cl_span, file: data/weber_table3_sectional_cl.csv,
           x_column: y_over_semispan_2y_b, y_column: cl, alpha_column: alpha_deg,
           label: "Weber & Brebner (1958), Table 3"}
  vtk: {use: vtk, config: {every: 10}}   # particles and lifting lines for ParaView
