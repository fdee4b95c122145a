# expect: polar_missing.yaml: engine.vehicle.surfaces.wing.airfoil.polar: file 'parts/no_such_polar.csv' not found
run: {name: bad, dt: 0.01, steps: 5}
engine:
  state: {v_N: [10, 0, 0]}
  vehicle:
    surfaces:
      wing: {span: 2.0, chord: 0.2, airfoil: {polar: parts/no_such_polar.csv}}
plugins:
  log: {enabled: false}
