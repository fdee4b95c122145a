# expect: use_two_colons.yaml: plugins.x.use: expected an installed plugin name or module:Class (got 'a:b:c')
run: {name: bad, dt: 0.01, steps: 5}
plugins:
  log: {enabled: false}
  x: {use: 'a:b:c'}
