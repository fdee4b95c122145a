# expect: log_file_traversal.yaml: plugins.log.config.file: must stay inside the run folder: '..' is not allowed (got '../../victim.txt')
run: {name: bad, dt: 0.01, steps: 5}
plugins:
  log: {config: {file: ../../victim.txt}}
