# The paper's experiments end to end through `soro experiment paper` (long timeout):
# experiment_tests (label "experiment"), the positioning pair, in the default run (about 5 min on
# 2 cores), and experiment_long_tests (label "long-experiment"), the other pairs and plants, outside
# it (`ctest -L long` runs them, about 20 min). The labels are regular expressions to ctest:
# -LE experiment skips both, -LE long only the long ones.
function(soro_add_experiment_test name labels)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE soro::soro GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SORO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SORO_BINARY_DIR="${PROJECT_BINARY_DIR}"
    SORO_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  add_dependencies(${name} soro_app)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_BINARY_DIR} DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 1800 LABELS "${labels}" ENVIRONMENT "OPENBLAS_NUM_THREADS=1\\;OMP_THREAD_LIMIT=1")
endfunction()

soro_add_experiment_test(experiment_tests experiment test_paper_experiment.cpp)
soro_add_experiment_test(experiment_long_tests long-experiment test_paper_experiment_long.cpp)
