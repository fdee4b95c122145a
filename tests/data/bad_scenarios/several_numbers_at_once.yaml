# expect: several_numbers_at_once.yaml: engine.rho: expected a finite number (got inf)
# expect: several_numbers_at_once.yaml: engine.state.euler_deg[0]: expected a finite number (got inf)
# expect: several_numbers_at_once.yaml: engine.state.v_N[0]: expected a finite number (got nan)
# expect: several_numbers_at_once.yaml: engine.state.v_N: expected 3 numbers (got 2: [nan, 0])
# expect: several_numbers_at_once.yaml: engine.state.omega_B[2]: expected a finite number (got -inf)
run: {name: bad, dt: 0.01, steps: 5}
engine:
  rho: .inf
  state: {v_N: [.nan, 0], euler_deg: [.inf, 0, 0], omega_B: [0, 0, -.inf]}
  vehicle: {include: ../../../configs/vehicles/weber_wing.yaml}
plugins:
  log: {enabled: false}
