# expect: name_hidden.yaml: run.name: must be a folder name of letters, digits and _ . + - (no spaces), starting with a letter, a digit or _ (got '.hidden')
run: {name: .hidden, dt: 0.01, steps: 5}
