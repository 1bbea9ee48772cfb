dkf_add_bench(bench_dkf SOURCES ${CMAKE_CURRENT_LIST_DIR}/dkf/bench_deep_step.cpp LIBS dkf_app benchmark::benchmark_main)
