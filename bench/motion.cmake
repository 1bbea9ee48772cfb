dkf_add_bench(bench_motion SOURCES ${CMAKE_CURRENT_LIST_DIR}/motion/bench_adaptive_source.cpp LIBS dkf_core benchmark::benchmark_main)
