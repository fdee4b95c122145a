# expect: log_file_nul_escape.yaml: plugins.log.config.file: expected a path inside the run folder, without control characters (got 'run\x00.mcap')
run: {name: bad, dt: 0.01, steps: 5}
plugins:
  log: {config: {file: "run\0.mcap"}}
