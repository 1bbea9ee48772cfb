# Sequence models (RNN, LSTM, GRU) on Eigen; depends on nothing of navigation.
add_library(dkf_learn INTERFACE)
target_link_libraries(dkf_learn INTERFACE Eigen3::Eigen)
