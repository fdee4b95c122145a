# expect: name_nul_escape.yaml: run.name: must be a folder name of letters, digits and _ . + - (no spaces), starting with a letter, a digit or _ (got 'a\x00b')
run: {name: "a\0b", dt: 0.01, steps: 5}
