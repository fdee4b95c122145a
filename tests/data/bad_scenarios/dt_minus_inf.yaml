# expect: dt_minus_inf.yaml: run.dt: expected a finite number (got -inf)
run: {name: bad, dt: -.inf, steps: 5}
