# expect: timefunc_sine_inf.yaml: plugins.kin.config.pitch.amplitude: expected a finite number (got inf)
run: {name: bad, dt: 0.01, steps: 5}
plugins:
  log: {enabled: false}
  kin:
    use: prescribed
    config:
      velocity_N: [10, 0, 0]
      pitch: {type: sine, amplitude: .inf, frequency: 2.0}
