# expect: connect_delay_huge.yaml: connect[0].delay: must be <= 1e+06 (got 1000000000000)
run: {name: bad, dt: 0.01, steps: 5}
plugins:
  log: {enabled: false}
connect:
  - {from: a/x, to: b/y, delay: 1000000000000}
