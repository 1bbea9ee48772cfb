# The Python module `dkf` (docs/python.md): one extension module, its sources split by topic.
file(GLOB DKF_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no link-time optimisation or stripping; the work is done in the static libraries.
pybind11_add_module(dkf_python MODULE NO_EXTRAS ${DKF_PYTHON_SOURCES})
target_link_libraries(dkf_python PRIVATE dkf_app dkf_warnings)
# Imported as `dkf`; in its own folder so that PYTHONPATH=<build>/python finds it and not the CLI.
set_target_properties(dkf_python PROPERTIES OUTPUT_NAME dkf LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_compile_definitions(dkf_python PRIVATE DKF_VERSION="${PROJECT_VERSION}")
# A unity build (DKF_UNITY_FRONTENDS): each file compiled pybind11's headers and the dkf_io headers
# again, about 18 s of CPU each; the module's own code is small beside them.
if(DKF_UNITY_FRONTENDS)
  set_target_properties(dkf_python PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
endif()
