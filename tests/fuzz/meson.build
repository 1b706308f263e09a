fuzz_mesh = executable('fuzz_mesh', files('fuzz_mesh.c'), dependencies : [core_dep],
  c_args : ['-fsanitize=fuzzer'], link_args : ['-fsanitize=fuzzer'])
fuzz_model = executable('fuzz_model', files('fuzz_model.c'), dependencies : [core_dep], link_with : test_shapes,
  c_args : ['-fsanitize=fuzzer'], link_args : ['-fsanitize=fuzzer'])
fuzz_session = executable('fuzz_session', files('fuzz_session.c', '../../tui/label/doc.c', '../../tui/label/session.c', '../../tui/fsutil.c',
  '../../tui/mesh_list.c', '../../tui/cli.c', '../../tui/wrap.c'), dependencies : [core_dep, render_dep],
  c_args : ['-fsanitize=fuzzer'], link_args : ['-fsanitize=fuzzer'])
fuzz_keys = executable('fuzz_keys', files('fuzz_keys.c', '../../tui/label/keys.c'), dependencies : [core_dep],
  c_args : ['-fsanitize=fuzzer'], link_args : ['-fsanitize=fuzzer'])
