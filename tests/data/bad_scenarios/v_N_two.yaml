# expect: v_N_two.yaml: engine.state.v_N: expected 3 numbers (got 2: [49.7, 0])
run: {name: bad, dt: 0.01, steps: 5}
engine:
  state: {v_N: [49.7, 0], euler_deg: [0, 4.2, 0]}
  vehicle: {include: ../../../configs/vehicles/weber_wing.yaml}
plugins:
  log: {enabled: false}
