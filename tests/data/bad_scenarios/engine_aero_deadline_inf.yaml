# expect: engine_aero_deadline_inf.yaml: plugins.aero.deadline_s: expected a finite number (got inf)
run: {name: bad, dt: 0.0025, steps: 4}
engine:
  state: {v_N: [49.7, 0.0, 0.0]}
  vehicle: {surfaces: {wing: {span: 2.0, chord: 0.5, n_span: 10}}}
plugins:
  log: {enabled: false}
  aero: {deadline_s: .inf}
