# expect: euler_two.yaml: engine.state.euler_deg: expected 3 numbers (got 2: [0, 4.2])
run: {name: bad, dt: 0.01, steps: 5}
engine:
  state: {v_N: [49.7, 0, 0], euler_deg: [0, 4.2]}
  vehicle: {include: ../../../configs/vehicles/weber_wing.yaml}
plugins:
  log: {enabled: false}
