# DJI 9443 rotor in hover, 5400 RPM, still sea-level air (FLOWUnsteady's rotorhover case:
# rho = 1.071778 kg/m^3 and a = 342.35 m/s of the experiment's day).
# Blades: lifting lines of 20 elements solved from their section polars at the effective angle
# (docs/theory_rotor.md); the wake is the VPM (rVPM, transposed stretching, Pedrizzetti
# relaxation, RK3) fed with 4 trailing particles per node and step, cores sigma = lambda 2 pi R /
# (36 * 4) = 0.0111 m (FLOWUnsteady's sigma_vpm_overwrite rule, lambda = 2.125), 36 steps per
# revolution (10 deg); no hub/tip loss factor (the wake is resolved). Measured here (5
# revolutions, mean of the last 2): CT 0.0736 +- 0.0035; with 2 particles per step (sigma 0.0223
# m, FLOWUnsteady's mid-low setting) 0.0694 +- 0.0014; with FLOWUnsteady's hub/tip factor on that
# ~0.062 (its mid-low gives 0.064). docs/theory_rotor.md "Hover". Reference: Zawodny & Boyd
# (2016) CT = 0.072 +- 0.0018 (propeller convention, n = RPM/60);
# URANS (Schenk 2020) blade loading; FLOWUnsteady: mid-low fidelity 0.064, high 0.073.
case: dji9443_hover
description: DJI 9443 rotor hovering at 5400 RPM, blade elements in a VPM wake
run: {name: dji9443_hover, dt: 3.0864197530864196e-04, steps: 180}   # 5 revolutions
engine:
  rho: 1.071778
  speed_of_sound: 342.35
  vehicle: {include: vehicles/dji9443_rotor.yaml}
  wake: {p_per_step: 4, sigma: 0.01113}
  particles_every: 36           # [ticks] aero/particles once per revolution
  vpm:
    integrator: rk3
    relaxation: pedrizzetti
    # relaxed with the third RK3 stage's ∇u: CT +0.05 % against a fresh evaluation at the new
    # positions, at 3 instead of 4 evaluations per step (docs/theory_fast.md "Scheme choices")
    relax_gradient: last_stage
    evaluator: {mode: auto, accuracy: 1.0e-4, precision: auto}
plugins:
  rotor:
    use: rotor_monitor
    config:
      rotors: [rotor]
      average_revs: 2
      reference:
        CT: 0.072
        CT_std: 0.0018
        source: "Zawodny & Boyd (2016)"
        loading_csv: data/dji9443_urans_loading_schenk2020.csv
        loading_source: "URANS, Schenk (2020)"
        thrust_history_csv: data/dji9443_urans_thrust_schenk2020.csv
        thrust_history_rpm: 5400
  vtk: {use: vtk, config: {every: 36}}   # particles and blade lifting lines for ParaView
