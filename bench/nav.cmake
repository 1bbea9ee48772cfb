dkf_add_bench(bench_nav SOURCES ${CMAKE_CURRENT_LIST_DIR}/nav/bench_ekf.cpp LIBS dkf_io benchmark::benchmark_main)
