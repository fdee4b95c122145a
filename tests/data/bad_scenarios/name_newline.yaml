# expect: name_newline.yaml: run.name: must be a folder name of letters, digits and _ . + - (no spaces), starting with a letter, a digit or _ (got 'a\nb')
run: {name: "a\nb", dt: 0.01, steps: 5}
