peakseg_exe = executable('peakseg',
  files('main.c', 'cli.c', 'fsutil.c', 'cmd_info.c', 'cmd_features.c', 'cmd_demo_data.c'),
  dependencies : [core_dep],
  c_args : ['-DPEAKSEG_VERSION="' + meson.project_version() + '"'],
  install : true)
