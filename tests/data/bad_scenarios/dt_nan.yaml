# expect: dt_nan.yaml: run.dt: expected a finite number (got nan)
run: {name: bad, dt: .nan, steps: 5}
