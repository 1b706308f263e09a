# Benchmark programs: not part of the library, not installed, never run by the test suite.
executable('subdivide', files('subdivide.c'), dependencies : [core_dep])
executable('read_bench', files('read_bench.c'), dependencies : [core_dep])
gmp = cc.find_library('gmp', required : false)
mpfr = cc.find_library('mpfr', required : false)
if cxx.has_header('CGAL/mesh_segmentation.h') and gmp.found() and mpfr.found()
  executable('sdf_vs_cgal', files('sdf_vs_cgal.cpp'), dependencies : [core_dep, gmp, mpfr],
    cpp_args : ['-Wno-unused-parameter', '-DCGAL_DISABLE_ROUNDING_MATH_CHECK'])
else
  message('CGAL not found: bench/sdf_vs_cgal is not built (apt-get install libcgal-dev)')
endif
executable('render_bench', files('render_bench.c'), dependencies : [core_dep, render_dep])
executable('psb_humans', files('psb_humans.c'), dependencies : [core_dep])
