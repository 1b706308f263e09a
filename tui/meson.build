peakseg_exe = executable('peakseg',
  files('main.c', 'cli.c', 'fsutil.c', 'cmd_info.c', 'cmd_features.c', 'cmd_demo_data.c', 'cmd_render.c', 'cmd_eval.c', 'eval_folder.c', 'cmd_train.c', 'cmd_segment.c', 'cmd_bench.c', 'bench_data.c', 'bench_user.c', 'bench_report.c', 'bench_final.c', 'mesh_list.c', 'mesh_category.c', 'seg_output.c', 'cmd_label.c', 'psb_categories.c',
        'label/keys.c', 'label/braille.c', 'label/doc.c', 'label/session.c', 'label/app.c', 'label/app_jobs.c', 'label/app_box.c', 'label/app_weights.c', 'label/app_fit.c', 'label/view.c', 'wrap.c', 'label/term_io.c', 'label/term_check.c'),
  dependencies : [core_dep, render_dep, ncurses_dep, vterm_dep],
  c_args : ['-DPEAKSEG_VERSION="' + meson.project_version() + '"'],
  install : true)
