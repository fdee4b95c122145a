# expect: velocity_two.yaml: plugins.kin.config.velocity_N: expected a list of 3 items (got 2: [10, 0])
run: {name: bad, dt: 0.01, steps: 5}
plugins:
  log: {enabled: false}
  kin:
    use: prescribed
    config:
      velocity_N: [10, 0]
