# expect: expr_constant_inf.yaml: plugins.kin.config.pivot_B[0]: expression '1/0' evaluates to inf
run: {name: bad, dt: 0.01, steps: 5}
plugins:
  log: {enabled: false}
  kin:
    use: prescribed
    config:
      velocity_N: [10, 0, 0]
      pivot_B: ["1/0", 0, 0]
