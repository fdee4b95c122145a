# expect: escape_char.yaml: invalid YAML: line 3, column 14: control character #x001b is not allowed
run: {name: bad, dt: 0.01, steps: 5}
description: [31mred
