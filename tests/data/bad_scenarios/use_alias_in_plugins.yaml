# expect: use_alias_in_plugins.yaml: invalid YAML: line 4, column 6: anchors (&name) and aliases (*name) are not allowed in a scenario file; use include: to share a block
run: {name: bad, dt: 0.01, steps: 5}
plugins:
  a: &p {use: vtk}
  b: *p
