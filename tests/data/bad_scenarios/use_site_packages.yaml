# expect: use_site_packages.yaml: plugins.x.use: cannot import 'pip._internal.cli.main': use: takes an installed plugin name
run: {name: bad, dt: 0.01, steps: 5}
plugins:
  log: {enabled: false}
  x: {use: 'pip._internal.cli.main:main'}
