# expect: pivot_nan.yaml: plugins.kin.config.pivot_B[1]: expected a finite number (got nan)
run: {name: bad, dt: 0.01, steps: 5}
plugins:
  log: {enabled: false}
  kin:
    use: prescribed
    config:
      velocity_N: [10, 0, 0]
      pivot_B: [0, .nan, 0]
