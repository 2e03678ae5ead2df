# robustness_tests: numerical failures stop a run cleanly (docs/errors.md, "Numerical failures"):
# each class provoked by a small scene run through the soro command, its message, the last good
# state and the outputs written so far checked; SIGINT and SIGTERM on `soro run` likewise.
soro_add_test(robustness_tests test_numerical_failures.cpp)
target_link_libraries(robustness_tests PRIVATE pugixml::pugixml nlohmann_json::nlohmann_json)

# A controller plugin whose law returns NaN at a chosen sample.
add_library(soro_nan_controller MODULE NaNController.cpp)
target_link_libraries(soro_nan_controller PRIVATE soro::soro)
target_compile_definitions(robustness_tests PRIVATE SORO_NAN_CONTROLLER="$<TARGET_FILE:soro_nan_controller>")
# A definition of its own: clang refuses the shared precompiled header for it.
set_source_files_properties(test_numerical_failures.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
add_dependencies(robustness_tests soro_app soro_nan_controller)
