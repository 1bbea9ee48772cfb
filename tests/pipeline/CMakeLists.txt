# The pipeline: a run over a data set, its outage study, the run streamed from a source.
dkf_add_test(test_pipeline SOURCES test_run.cpp test_outage_study.cpp test_run_stream.cpp test_replay_filter.cpp test_live_run.cpp test_batch_thread.cpp LIBS dkf_core)
