find_package(GTest REQUIRED)
include(GoogleTest)

# soro_add_test(NAME sources...): one GoogleTest executable per test area.
function(soro_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE soro::soro GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SORO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SORO_BINARY_DIR="${PROJECT_BINARY_DIR}"
    SORO_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_BINARY_DIR} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "OPENBLAS_NUM_THREADS=1\\;OMP_THREAD_LIMIT=1")
endfunction()

# soro_add_numerics_test(NAME LIB sources...): a test of one numerics library alone (no Simbody).
function(soro_add_numerics_test name lib)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ${lib} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SORO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SORO_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_BINARY_DIR} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "OPENBLAS_NUM_THREADS=1\\;OMP_THREAD_LIMIT=1")
endfunction()

foreach(area core multibody softbody constraint control sweep mesh fem examples validation io experiments errors robustness)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

# The libFuzzer targets, their regression inputs and short fuzz runs (checking build only).
if(SORO_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
