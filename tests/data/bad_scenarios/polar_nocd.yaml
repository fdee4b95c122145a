# expect: polar_nocd.yaml: engine.vehicle.surfaces.wing.airfoil: polar file nocd_polar.csv: cannot read it as a polar CSV: no column 'cd' (columns: alpha, cl, cm)
run: {name: bad, dt: 0.01, steps: 5}
engine:
  state: {v_N: [10, 0, 0]}
  vehicle:
    surfaces:
      wing: {span: 2.0, chord: 0.2, airfoil: {polar: parts/nocd_polar.csv}}
plugins:
  log: {enabled: false}
