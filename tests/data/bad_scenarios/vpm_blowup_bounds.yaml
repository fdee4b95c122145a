# expect: vpm_blowup_bounds.yaml: engine.vpm.blowup_growth: must be > 1 (got 1.0)
# expect: vpm_blowup_bounds.yaml: engine.vpm.blowup_enstrophy: expected a finite number (got nan)
run: {name: bad, dt: 0.01, steps: 5}
engine:
  vpm: {blowup_growth: 1.0, blowup_enstrophy: .nan}
  initial_field:
    - {type: ring, radius: 0.5, core_radius: 0.05, circulation: 1.0, center: [0.0, 0.0, 0.0],
       axis: [1.0, 0.0, 0.0], n_azimuth: 20, n_layers: 1}
plugins:
  log: {enabled: false}
