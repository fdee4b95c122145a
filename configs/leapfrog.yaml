# Leapfrogging vortex rings (FLOWVPM's classic test): two coaxial rings R = 0.7906 m,
# a = 0.1 R, Γ = 1 m^2/s, 0.5 R apart, Re = Γ/ν = 3000 with core spreading (reset at β = 1.5).
# 60 cross-sections of 9 particles per ring (σ = 2πR/60 = 0.083 m): 1080 particles.
# The rear ring contracts, speeds up and passes through the front one, again and again.
# Checks (summary figures of the `rings` monitor; tests/validation/test_vpm_leapfrog.py for the
# inviscid invariants): pass_throughs >= 2 (about 4 in these 5 s), vorticity_drift at round-off,
# impulse_drift small.
case: leapfrog
description: two coaxial vortex rings leapfrogging, Re = 3000
run: {name: leapfrog, dt: 0.025, steps: 200}
engine:
  vpm:
    kernel: gaussian_erf
    formulation: classic
    stretching: transposed
    viscous: core_spreading
    nu: 3.3333333333333335e-4
    beta: 1.5
    relaxation: pedrizzetti
    rlxf: 0.3
    integrator: rk3
    evaluator: {mode: direct}
  initial_field:
    - {type: ring, radius: 0.7906, core_radius: 0.07906, circulation: 1.0,
       center: [0.0, 0.0, 0.0], axis: [1.0, 0.0, 0.0], n_azimuth: 60, n_layers: 1}
    - {type: ring, radius: 0.7906, core_radius: 0.07906, circulation: 1.0,
       center: [0.3953, 0.0, 0.0], axis: [1.0, 0.0, 0.0], n_azimuth: 60, n_layers: 1}
plugins:
  # the ring monitor samples every field (engine.particles_every: 1); the log keeps every 10th
  log: {config: {every: {aero/particles: 10}}}
  rings:
    use: vortex_rings
    config: {n_rings: 2}
  vtk: {use: vtk, config: {every: 20, surfaces: false}}
