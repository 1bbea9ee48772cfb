# Speed of the learn layer; tools/learn/compare_pytorch_speed.py times PyTorch on the same names.
dkf_add_bench(bench_learn SOURCES ${CMAKE_CURRENT_LIST_DIR}/learn/bench_learn.cpp LIBS dkf_learn)
# The 1-D conv net; tools/learn/compare_conv_speed.py times PyTorch on the same names.
dkf_add_bench(bench_conv SOURCES ${CMAKE_CURRENT_LIST_DIR}/learn/bench_conv.cpp LIBS dkf_learn)
