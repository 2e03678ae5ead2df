# The Python package's tests (pytest, Debian's python3-pytest), one ctest test; only where the
# package is built (not in the checking build: plugin/python/CMakeLists.txt).
if(NOT TARGET soro_python)
  return()
endif()
get_property(soro_python_executable GLOBAL PROPERTY SORO_PYTHON_EXECUTABLE)
add_test(NAME python.pytest
         COMMAND ${soro_python_executable} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
         WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
set_tests_properties(python.pytest PROPERTIES
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SORO_BUILD_DIR=${PROJECT_BINARY_DIR};SORO_BIN=$<TARGET_FILE:soro_app>;SORO_SOURCE_DIR=${PROJECT_SOURCE_DIR};OPENBLAS_NUM_THREADS=1;OMP_THREAD_LIMIT=1"
  LABELS python)
