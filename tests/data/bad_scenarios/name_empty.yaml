# expect: name_empty.yaml: run.name: must be a folder name of letters, digits and _ . + - (no spaces), starting with a letter, a digit or _ (got '')
run: {name: '', dt: 0.01, steps: 5}
