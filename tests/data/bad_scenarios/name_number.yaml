# expect: name_number.yaml: run.name: expected a string (got 123)
run: {name: 123, dt: 0.01, steps: 5}
