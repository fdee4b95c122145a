# expect: v_N_nested.yaml: engine.state.v_N[0]: expected a number (got [1, 2, 3])
# expect: v_N_nested.yaml: engine.state.v_N: expected 3 numbers (got 1: [[1, 2, 3]])
run: {name: bad, dt: 0.01, steps: 5}
engine:
  state: {v_N: [[1, 2, 3]]}
  vehicle: {include: ../../../configs/vehicles/weber_wing.yaml}
plugins:
  log: {enabled: false}
