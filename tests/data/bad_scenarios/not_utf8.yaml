# expect: not_utf8.yaml: not UTF-8 text: byte 0xe9 at line 3, column 17 (save the file as UTF-8)
run: {name: bad, dt: 0.01, steps: 5}
description: Café wing
