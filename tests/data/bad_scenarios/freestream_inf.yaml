# expect: freestream_inf.yaml: engine.freestream_N[0]: expected a finite number (got inf)
run: {name: bad, dt: 0.01, steps: 5}
engine:
  freestream_N: [.inf, 0, 0]
  state: {v_N: [49.7, 0, 0]}
  vehicle: {include: ../../../configs/vehicles/weber_wing.yaml}
plugins:
  log: {enabled: false}
