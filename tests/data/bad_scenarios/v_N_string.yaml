# expect: v_N_string.yaml: engine.state.v_N: expected a list (got 'fast')
run: {name: bad, dt: 0.01, steps: 5}
engine:
  state: {v_N: fast}
  vehicle: {include: ../../../configs/vehicles/weber_wing.yaml}
plugins:
  log: {enabled: false}
