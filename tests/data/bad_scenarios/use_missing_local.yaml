# expect: use_missing_local.yaml: plugins.x.use: cannot import 'vh_no_such_local_module': use: takes an installed plugin name
run: {name: bad, dt: 0.01, steps: 5}
plugins:
  log: {enabled: false}
  x: {use: 'vh_no_such_local_module:Plugin'}
