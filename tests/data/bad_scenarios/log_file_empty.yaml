# expect: log_file_empty.yaml: plugins.log.config.file: expected a path inside the run folder (got an empty name)
run: {name: bad, dt: 0.01, steps: 5}
plugins:
  log: {config: {file: ''}}
