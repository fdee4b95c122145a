# expect: deadline_string_and_week.yaml: plugins.log.deadline_s: expected a number (got 'soon')
# expect: deadline_string_and_week.yaml: plugins.fdm.deadline_s: must be <= 604800 (got 1000000000.0)
run: {name: bad, dt: 0.001, steps: 5}
plugins:
  log: {enabled: false, deadline_s: soon}
  fdm:
    use: jsbsim
    config: {earth: flat, mass: {mass: 1.0, principal: [0.05, 0.08, 0.10]}, initial: {altitude: 1000.0}}
    deadline_s: 1e9
