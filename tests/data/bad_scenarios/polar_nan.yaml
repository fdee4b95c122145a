# expect: polar_nan.yaml: engine.vehicle.surfaces.wing.airfoil: polar file nan_polar.csv: cannot read it as a polar CSV: polar 'nan_polar': cl has non-finite values
run: {name: bad, dt: 0.01, steps: 5}
engine:
  state: {v_N: [10, 0, 0]}
  vehicle:
    surfaces:
      wing: {span: 2.0, chord: 0.2, airfoil: {polar: parts/nan_polar.csv}}
plugins:
  log: {enabled: false}
