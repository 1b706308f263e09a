test_shapes = static_library('testshapes', files('shapes.c'), dependencies : [core_dep])
test_env = ['PEAKSEG=' + peakseg_exe.full_path(), 'SHARED=' + meson.project_source_root() / '..' / 'shared',
            'TESTS_SRC=' + meson.current_source_dir()]
foreach t : ['topology', 'gc', 'sdf', 'agd', 'io', 'demo', 'features', 'metrics', 'graphcut', 'dpc', 'mlp', 'overseg', 'engine', 'merge', 'patch_rand', 'vote', 'join', 'split', 'disc', 'parallel', 'segprice', 'tube', 'atomic']
  exe = executable('test_' + t, files('test_' + t + '.c'), dependencies : [core_dep], link_with : test_shapes)
  test(t, exe, env : test_env, timeout : 300, suite : 'core')
endforeach
render_test = executable('test_render', files('test_render.c'), dependencies : [core_dep, render_dep], link_with : test_shapes)
test('render', render_test, env : test_env, timeout : 300, suite : 'render', depends : [png_plugin])
label_test = executable('test_label', files('test_label.c', '../tui/label/braille.c', '../tui/label/keys.c', '../tui/wrap.c'),
  dependencies : [core_dep], link_with : test_shapes)
test('label', label_test, env : test_env, timeout : 300, suite : 'tui')
session_test = executable('test_session', files('test_session.c', '../tui/label/doc.c', '../tui/label/session.c', '../tui/fsutil.c',
  '../tui/mesh_list.c', '../tui/cli.c', '../tui/wrap.c'), dependencies : [core_dep, render_dep])
test('session', session_test, env : test_env, timeout : 300, suite : 'tui')
categories_test = executable('test_categories', files('test_categories.c', '../tui/mesh_category.c', '../tui/mesh_list.c',
  '../tui/psb_categories.c', '../tui/cli.c', '../tui/wrap.c'), dependencies : [core_dep, render_dep])
test('categories', categories_test, env : test_env, timeout : 60, suite : 'tui')
psb = executable('test_psb', files('test_psb.c'), dependencies : [core_dep])
test('psb', psb, env : test_env, timeout : 300, suite : 'data')
test('label-ui', find_program('label_test.sh'), env : test_env, timeout : 600, suite : 'tui', depends : [peakseg_exe, png_plugin])
test('cli', find_program('cli_test.sh'), env : test_env, timeout : 300, suite : 'cli', depends : [peakseg_exe])
test('demo-quality', find_program('demo_quality.sh'), env : test_env, timeout : 600, suite : 'engine', depends : [peakseg_exe])
