# Studies run on top of the pipeline: the motion source's numbers tuned through the filter.
target_sources(dkf_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/motion_tuning.cpp
)
