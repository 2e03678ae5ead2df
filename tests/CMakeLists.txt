find_package(GTest REQUIRED)
include(GoogleTest)

# The flags of every soro test executable.
function(soro_test_flags name)
  target_link_libraries(${name} PRIVATE soro::soro GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SORO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SORO_BINARY_DIR="${PROJECT_BINARY_DIR}"
    SORO_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
endfunction()

# GoogleTest, Simbody and Eigen precompiled once for all the test executables (they compile with
# the same flags): soro_test_pch only exists to hold that header.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/soro_test_pch.cpp "int main() { return 0; }\n")
add_executable(soro_test_pch ${CMAKE_CURRENT_BINARY_DIR}/soro_test_pch.cpp)
soro_test_flags(soro_test_pch)
target_precompile_headers(soro_test_pch PRIVATE <gtest/gtest.h> <Simbody.h> <Eigen/Core> <Eigen/Sparse>)

# soro_add_test(NAME sources...): one GoogleTest executable per test area.
function(soro_add_test name)
  add_executable(${name} ${ARGN})
  soro_test_flags(${name})
  target_precompile_headers(${name} REUSE_FROM soro_test_pch)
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

foreach(area core multibody softbody constraint control sweep mesh fem examples validation io view experiments errors robustness softrobots python)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

# The libFuzzer targets, their regression inputs and short fuzz runs (checking build only).
if(SORO_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
