# The paper's experiments end to end through `soro experiment paper`: minutes per test (label
# "experiment", long timeout); ctest -L experiment runs them alone, ctest -LE experiment without.
add_executable(experiment_tests test_paper_experiment.cpp)
target_link_libraries(experiment_tests PRIVATE soro::soro GTest::gtest GTest::gtest_main)
target_compile_definitions(experiment_tests PRIVATE
  SORO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SORO_BINARY_DIR="${PROJECT_BINARY_DIR}"
  SORO_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
add_dependencies(experiment_tests soro_app)
gtest_discover_tests(experiment_tests WORKING_DIRECTORY ${PROJECT_BINARY_DIR} DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 1800 LABELS experiment ENVIRONMENT "OPENBLAS_NUM_THREADS=1\\;OMP_THREAD_LIMIT=1")
