# expect: steps_1e300.yaml: run.steps: expected an integer of at most 64 bits (got 1e+300)
run: {name: bad, dt: 0.01, steps: 1e300}
