# expect: name_colon.yaml: run.name: must be a folder name of letters, digits and _ . + - (no spaces), starting with a letter, a digit or _ (got 'con:x')
run: {name: 'con:x', dt: 0.01, steps: 5}
