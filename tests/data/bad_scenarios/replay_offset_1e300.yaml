# expect: replay_offset_1e300.yaml: plugins.rp.config.offset: must be <= 9.22337e+09 (got 1e+300)
run: {name: bad, dt: 0.01, steps: 2}
plugins:
  log: {enabled: false}
  rp: {use: replay, config: {file: nope.mcap, signals: ["a/*"], offset: 1e300}}
