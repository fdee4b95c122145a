# expect: euler_nan.yaml: engine.state.euler_deg[1]: expected a finite number (got nan)
run: {name: bad, dt: 0.01, steps: 5}
engine:
  state: {v_N: [49.7, 0, 0], euler_deg: [0, .nan, 0]}
  vehicle: {include: ../../../configs/vehicles/weber_wing.yaml}
plugins:
  log: {enabled: false}
