dkf_add_test(test_geodesy SOURCES test_wgs84.cpp LIBS dkf_core ${GeographicLib_LIBRARIES})
target_include_directories(test_geodesy SYSTEM PRIVATE ${GeographicLib_INCLUDE_DIRS})
