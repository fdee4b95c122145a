# expect: deadline_negative.yaml: plugins.fdm.deadline_s: must be > 0 (got -1)
run: {name: bad, dt: 0.001, steps: 5}
plugins:
  log: {enabled: false}
  fdm:
    use: jsbsim
    config: {earth: flat, mass: {mass: 1.0, principal: [0.05, 0.08, 0.10]}, initial: {altitude: 1000.0}}
    deadline_s: -1
