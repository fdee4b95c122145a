# expect: parts/nan_vehicle.yaml: engine.vehicle.surfaces.wing.chord: expected a finite number (got nan)
run: {name: bad, dt: 0.01, steps: 5}
engine:
  state: {v_N: [10, 0, 0]}
  vehicle: {include: parts/nan_vehicle.yaml}
plugins:
  log: {enabled: false}
