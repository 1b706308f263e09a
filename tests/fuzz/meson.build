fuzz_mesh = executable('fuzz_mesh', files('fuzz_mesh.c'), dependencies : [core_dep],
  c_args : ['-fsanitize=fuzzer'], link_args : ['-fsanitize=fuzzer'])
