# expect: name_space.yaml: run.name: must be a folder name of letters, digits and _ . + - (no spaces), starting with a letter, a digit or _ (got 'my run')
run: {name: my run, dt: 0.01, steps: 5}
