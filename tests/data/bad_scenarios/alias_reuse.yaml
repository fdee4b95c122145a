# expect: alias_reuse.yaml: invalid YAML: line 2, column 7: anchors (&name) and aliases (*name) are not allowed in a scenario file; use include: to share a block
base: &b {name: bad, dt: 0.01, steps: 5}
run: *b
