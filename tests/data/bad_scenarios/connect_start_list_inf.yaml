# expect: connect_start_list_inf.yaml: connect[0].start: expected finite numbers (got inf at start[1])
run: {name: bad, dt: 0.01, steps: 5}
plugins:
  log: {enabled: false}
connect:
  - {from: a/x, to: b/y, delay: 1, start: [0.0, .inf]}
