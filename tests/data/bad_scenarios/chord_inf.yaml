# expect: chord_inf.yaml: engine.vehicle.surfaces.wing.chord: expected a finite number (got inf)
run: {name: bad, dt: 0.01, steps: 5}
engine:
  state: {v_N: [10, 0, 0]}
  vehicle:
    surfaces:
      wing: {span: 2.0, chord: .inf}
plugins:
  log: {enabled: false}
