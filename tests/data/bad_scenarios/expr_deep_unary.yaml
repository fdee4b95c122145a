# expect: expr_deep_unary.yaml: plugins.kin.config.pitch: expression nested more than 200 levels deep (each operator and call is a level): '----------------------------------------'...
run: {name: bad, dt: 0.01, steps: 5}
plugins:
  log: {enabled: false}
  kin:
    use: prescribed
    config:
      velocity_N: [10, 0, 0]
      pitch: "------------------------------------------------------------------------------------------------------------------------------------------------------------------------------------------------------------------------------------------------------------------------------------------------------------t"
