dkf_add_test(test_io SOURCES test_kitti_reader.cpp test_csv_readers.cpp test_config.cpp test_atomic_file.cpp test_results_writer.cpp LIBS dkf_io)
dkf_add_test(test_kitti_ekf SOURCES test_kitti_ekf.cpp LIBS dkf_io)
dkf_add_test(test_fuzz_regressions SOURCES test_fuzz_regressions.cpp LIBS dkf_io)
dkf_add_test(test_formats SOURCES test_formats.cpp LIBS dkf_io)
