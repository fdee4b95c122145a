# expect: v_N_nan.yaml: engine.state.v_N[0]: expected a finite number (got nan)
run: {name: bad, dt: 0.01, steps: 5}
engine:
  state: {v_N: [.nan, 0, 0], euler_deg: [0, 4.2, 0]}
  vehicle: {include: ../../../configs/vehicles/weber_wing.yaml}
plugins:
  log: {enabled: false}
