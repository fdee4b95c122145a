# expect: use_antigravity.yaml: plugins.x.use: cannot import 'antigravity': use: takes an installed plugin name
run: {name: bad, dt: 0.01, steps: 5}
plugins:
  log: {enabled: false}
  x: {use: 'antigravity:fly'}
