# expect: connect_delay_past_the_run.yaml: connect[0].delay: must be at most the run's 5 steps (got 6: the input would never see the output)
run: {name: bad, dt: 0.01, steps: 5}
plugins:
  log: {enabled: false}
connect:
  - {from: a/x, to: b/y, delay: 6}
