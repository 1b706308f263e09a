core_src = files(
  'ps_error.c', 'mesh.c', 'triangulate.c', 'radix_sort.c', 'topology.c', 'orient.c', 'geometry.c',
  'shape.c', 'parallel.c', 'dual_dijkstra.c',
  'io/read_file.c', 'io/text_scan.c', 'io/off_native.c', 'io/prescan_obj.c', 'io/prescan_ply.c',
  'io/prescan_stl.c', 'io/mesh_load.c', 'io/openmesh_shim.cpp', 'io/mesh_write.c',
  'features/features.c', 'features/gc.c', 'features/sdf.c', 'features/agd.c', 'features/tube.c',
  'demo/implicit.c', 'demo/marching_tets.c', 'demo/creature.c',
  'atomic_file.c', 'seg_io.c', 'hungarian.c', 'metrics.c', 'maxflow.c', 'alpha_expansion.c', 'dpc.c', 'kdtree.c', 'dpc_cutoff.c', 'dpc_density.c', 'mlp.c', 'mlp_gemm.c', 'overseg.c', 'patch_graph.c', 'segmenter.c', 'prepare.c', 'joint.c', 'finish_labels.c', 'model.c', 'train.c', 'segment.c', 'segment_penalty.c', 'patch_rand.c', 'merge_flat.c', 'merge_small.c', 'split_creases.c', 'disc_average.c', 'label_vote.c', 'label_join.c', 'tune_cleanup.c', 'tune_folds.c', 'ensemble.c', 'model_io.c', 'prep_cache.c',
)
# OpenMesh headers trip -Wextra's unused-parameter checks; silence them for the shim only.
# errno from sqrt and friends is never read; without it the compiler may vectorise loops that call them.
# No fused multiply-add where the source has a product and a sum: results must not depend on the CPU.
core_c_args = meson.get_compiler('c').get_supported_arguments(['-fno-math-errno', '-ffp-contract=off'])
core_lib = static_library('peaksegcore', core_src,
  c_args : core_c_args,
  dependencies : [m_dep, thread_dep, openmesh_dep, embree_dep, metis_dep],
  cpp_args : ['-Wno-unused-parameter', '-Wno-deprecated-copy'],
  include_directories : include_directories('.'))
core_dep = declare_dependency(link_with : core_lib, include_directories : include_directories('.'),
  dependencies : [m_dep, thread_dep, metis_dep])
