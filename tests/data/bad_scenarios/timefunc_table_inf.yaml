# expect: timefunc_table_inf.yaml: plugins.kin.config.pitch.values[1]: expected a finite number (got inf)
run: {name: bad, dt: 0.01, steps: 5}
plugins:
  log: {enabled: false}
  kin:
    use: prescribed
    config:
      velocity_N: [10, 0, 0]
      pitch: {type: table, t: [0, 1], values: [0, .inf]}
