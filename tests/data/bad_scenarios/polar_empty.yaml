# expect: polar_empty.yaml: engine.vehicle.surfaces.wing.airfoil: polar file empty_polar.csv: cannot read it as a polar CSV: no rows of numbers under the header
run: {name: bad, dt: 0.01, steps: 5}
engine:
  state: {v_N: [10, 0, 0]}
  vehicle:
    surfaces:
      wing: {span: 2.0, chord: 0.2, airfoil: {polar: parts/empty_polar.csv}}
plugins:
  log: {enabled: false}
