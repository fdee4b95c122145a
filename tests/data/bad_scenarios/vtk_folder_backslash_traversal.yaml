# expect: vtk_folder_backslash_traversal.yaml: plugins.vtk.config.folder: must stay inside the run folder: '..' is not allowed (got '..\\\\out')
run: {name: bad, dt: 0.01, steps: 5}
plugins:
  log: {enabled: false}
  vtk: {use: vtk, config: {folder: '..\\out'}}
