# expect: not_utf8_key.yaml: not UTF-8 text: byte 0xff at line 3, column 1 (save the file as UTF-8)
run: {name: bad, dt: 0.01, steps: 5}
ÿþplugins: {}
