# expect: v_N_four.yaml: engine.state.v_N: expected 3 numbers (got 4: [49.7, 0, 0, 1])
run: {name: bad, dt: 0.01, steps: 5}
engine:
  state: {v_N: [49.7, 0, 0, 1], euler_deg: [0, 4.2, 0]}
  vehicle: {include: ../../../configs/vehicles/weber_wing.yaml}
plugins:
  log: {enabled: false}
