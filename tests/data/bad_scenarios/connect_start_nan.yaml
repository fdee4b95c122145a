# expect: connect_start_nan.yaml: connect[0].start: expected a finite number or a list (got nan)
run: {name: bad, dt: 0.01, steps: 5}
plugins:
  log: {enabled: false}
connect:
  - {from: a/x, to: b/y, delay: 1, start: .nan}
