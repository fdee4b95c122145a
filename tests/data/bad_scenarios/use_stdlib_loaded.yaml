# expect: use_stdlib_loaded.yaml: plugins.x.use: plugin 'os:system' resolves to <built-in function system>, which is not a Plugin subclass
run: {name: bad, dt: 0.01, steps: 5}
plugins:
  log: {enabled: false}
  x: {use: 'os:system'}
