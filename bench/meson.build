# bench/ programs are added with the benchmarks
