# expect: span_nan.yaml: engine.vehicle.surfaces.wing.span: expected a finite number (got nan)
run: {name: bad, dt: 0.01, steps: 5}
engine:
  state: {v_N: [10, 0, 0]}
  vehicle:
    surfaces:
      wing: {span: .nan, chord: 0.2}
plugins:
  log: {enabled: false}
