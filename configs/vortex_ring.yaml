# One thin vortex ring (FLOWVPM's test ring: R = 0.7906 m, a = 0.1 R, Γ = 1 m^2/s), inviscid.
#
# Discretisation (vortexhub.core.vpm.init_fields.vortex_ring, after FLOWVPM's addvortexring):
# 94 cross-sections of 9 particles (1 layer around the centre, equal-area cells of a uniform
# core of radius a), Gaussian-erf cores σ = 2πR/94 = 0.0528 m: 846 particles. dt = 0.02 s is
# ~1/12 of the core's turnover time 2πa / (Γ/2πa).
# Check (tests/validation/test_vpm_ring.py; summary figures of the `rings` monitor): the
# centroid speed over the last 75 % of the run against Saffman's thin-ring formula for the
# core these particles make (U = Γ/4πR (ln 8R + C), C from the smoothed core): ring_speed_error
# < 0.02. The classic VPM is used here: at this resolution the reformulated VPM runs 4 % slow
# (see docs/theory_vpm.md).
case: vortex_ring
description: isolated vortex ring, translation speed against the thin-ring formula
run: {name: vortex_ring, dt: 0.02, steps: 100}
engine:
  vpm:
    kernel: gaussian_erf
    formulation: classic
    stretching: transposed
    viscous: inviscid
    relaxation: pedrizzetti
    rlxf: 0.3
    integrator: rk3
    evaluator: {mode: direct}
  initial_field:
    - {type: ring, radius: 0.7906, core_radius: 0.07906, circulation: 1.0,
       center: [0.0, 0.0, 0.0], axis: [1.0, 0.0, 0.0], n_azimuth: 94, n_layers: 1}
plugins:
  # the ring monitor samples every field (engine.particles_every: 1); the log keeps every 10th
  log: {config: {every: {aero/particles: 10}}}
  rings:
    use: vortex_rings
    config: {n_rings: 1, skip_fraction: 0.25}
  vtk: {use: vtk, config: {every: 25, surfaces: false}}
