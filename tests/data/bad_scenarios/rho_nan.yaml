# expect: rho_nan.yaml: engine.rho: expected a finite number (got nan)
run: {name: bad, dt: 0.01, steps: 5}
engine:
  rho: .nan
  state: {v_N: [49.7, 0, 0]}
  vehicle: {include: ../../../configs/vehicles/weber_wing.yaml}
plugins:
  log: {enabled: false}
