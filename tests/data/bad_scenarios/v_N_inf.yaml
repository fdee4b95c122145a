# expect: v_N_inf.yaml: engine.state.v_N[1]: expected a finite number (got -inf)
run: {name: bad, dt: 0.01, steps: 5}
engine:
  state: {v_N: [49.7, -.inf, 0], euler_deg: [0, 4.2, 0]}
  vehicle: {include: ../../../configs/vehicles/weber_wing.yaml}
plugins:
  log: {enabled: false}
