# render/: the CPU rasterizer and its outputs. Needs only core's mesh types; OpenImageIO lives in a plugin.
chafa_dep = dependency('chafa', required : false)
render_args = chafa_dep.found() ? ['-DPS_HAVE_CHAFA'] : []
render_lib = static_library('peaksegrender',
  files('palette.c', 'raster.c', 'camera.c', 'render.c', 'term.c', 'term_chafa.c', 'png.c'),
  c_args : render_args,
  dependencies : [m_dep, chafa_dep, cc.find_library('dl', required : false)],
  include_directories : include_directories('..'))
render_dep = declare_dependency(link_with : render_lib, dependencies : [chafa_dep, cc.find_library('dl', required : false)])

oiio_dep = dependency('OpenImageIO')
png_plugin = shared_module('peakseg-png', files('png_oiio.cpp'),
  name_prefix : '',
  dependencies : [oiio_dep],
  cpp_args : ['-Wno-unused-parameter', '-Wno-deprecated-declarations'],
  install : true, install_dir : get_option('libdir') / 'peakseg')
