# expect: plugin_names_two.yaml: plugins.a b: plugin name 'a b' must start with a letter or '_' and contain only letters, digits, '_' and '-'
# expect: plugin_names_two.yaml: plugins.1x: plugin name '1x' must start with a letter or '_' and contain only letters, digits, '_' and '-'
run: {name: bad, dt: 0.01, steps: 2}
plugins:
  log: {enabled: false}
  "a b": {use: vtk}
  1x: {use: vtk}
