# render/ — the CPU rasterizer (issue #4); nothing is built here yet.
