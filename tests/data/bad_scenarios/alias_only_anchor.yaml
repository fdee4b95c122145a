# expect: alias_only_anchor.yaml: invalid YAML: line 2, column 6: anchors (&name) and aliases (*name) are not allowed in a scenario file; use include: to share a block
run: &r {name: bad, dt: 0.01, steps: 5}
