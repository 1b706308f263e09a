project('peakseg', ['c', 'cpp'],
  version : '0.1.0',
  license : 'MIT',
  meson_version : '>= 0.63',
  default_options : ['c_std=c17', 'cpp_std=c++17', 'warning_level=2', 'buildtype=release', 'b_ndebug=if-release'])

cc = meson.get_compiler('c')
cxx = meson.get_compiler('cpp')
add_project_arguments('-D_GNU_SOURCE', language : 'c')
if get_option('fuzz')
  # coverage instrumentation for everything the fuzz target links
  add_project_arguments('-fsanitize=fuzzer-no-link', language : ['c', 'cpp'])
endif

m_dep = cc.find_library('m')
thread_dep = dependency('threads')
openmesh_dep = dependency('openmesh')

# Embree 4 ships embree4.pc; Debian 12's Embree 3.13 ships only cmake files (core/features/sdf.c picks
# the header and API by RTC_VERSION_MAJOR).
embree_dep = dependency('embree4', required : false)
if not embree_dep.found()
  embree_dep = dependency('embree', method : 'cmake', required : false)
endif
if not embree_dep.found()
  embree_dep = cc.find_library('embree3', has_headers : ['embree3/rtcore.h'])
endif

ncurses_dep = dependency('ncursesw')
vterm_dep = dependency('vterm')
metis_dep = cc.find_library('metis', has_headers : ['metis.h'])  # Debian's METIS ships no pkg-config file
subdir('core')
subdir('render')
subdir('tui')
subdir('tests')
subdir('bench')
if get_option('fuzz')
  subdir('tests/fuzz')
endif
