# The SoftRobots tutorial cable robots of scenes/softrobots/ against SOFA's reference and against
# their own dynamic runs (reference data outside the repository: skipped when absent).
soro_add_test(softrobots_tests test_softrobots.cpp)
# The Trunk quasi-static against its dynamic run: about two minutes in Release, so under the
# "experiment" label (in the default run, not in the sanitizer build's).
add_executable(softrobots_trunk_static_tests test_trunk_static.cpp)
soro_test_flags(softrobots_trunk_static_tests)
target_precompile_headers(softrobots_trunk_static_tests REUSE_FROM soro_test_pch)
gtest_discover_tests(softrobots_trunk_static_tests WORKING_DIRECTORY ${PROJECT_BINARY_DIR} DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 1200 LABELS experiment ENVIRONMENT "OPENBLAS_NUM_THREADS=1\\;OMP_THREAD_LIMIT=1")
