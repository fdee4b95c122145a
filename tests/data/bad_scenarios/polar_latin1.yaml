# expect: polar_latin1.yaml: engine.vehicle.surfaces.wing.airfoil: polar file latin1_polar.csv: cannot read it as a polar CSV: not UTF-8 text
run: {name: bad, dt: 0.01, steps: 5}
engine:
  state: {v_N: [10, 0, 0]}
  vehicle:
    surfaces:
      wing: {span: 2.0, chord: 0.2, airfoil: {polar: parts/latin1_polar.csv}}
plugins:
  log: {enabled: false}
