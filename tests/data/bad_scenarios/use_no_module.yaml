# expect: use_no_module.yaml: plugins.x.use: expected an installed plugin name or module:Class (got ':Class')
run: {name: bad, dt: 0.01, steps: 5}
plugins:
  log: {enabled: false}
  x: {use: ':Class'}
