# expect: mass_inf.yaml: plugins.fdm.config.mass.mass: expected a finite number (got inf)
run: {name: bad, dt: 0.001, steps: 5}
plugins:
  log: {enabled: false}
  fdm:
    use: jsbsim
    config:
      earth: flat
      mass: {mass: .inf, principal: [0.05, 0.08, 0.10]}
      initial: {altitude: 1000.0}
