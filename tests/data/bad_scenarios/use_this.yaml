# expect: use_this.yaml: plugins.x.use: cannot import 'this': use: takes an installed plugin name
run: {name: bad, dt: 0.01, steps: 5}
plugins:
  log: {enabled: false}
  x: {use: 'this:s'}
