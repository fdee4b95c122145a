# expect: mass_negative_and_inertia.yaml: plugins.fdm.config.mass.mass: must be > 0 (got -1.0)
# expect: mass_negative_and_inertia.yaml: plugins.fdm.config.mass: inertia_B breaks the triangle inequality of a rigid body: principal moments [0.05, 0.08, 0.5] [kg m^2] (the two smallest must sum to at least the largest)
run: {name: bad, dt: 0.001, steps: 5}
plugins:
  log: {enabled: false}
  fdm:
    use: jsbsim
    config:
      earth: flat
      mass: {mass: -1.0, principal: [0.05, 0.08, 0.5]}
      initial: {altitude: 1000.0}
