# errors_tests: the catalogue of bad inputs of docs/errors.md (one test per entry: message, file,
# line and column, and the line `soro check` prints), and docs/errors.md checked against it.
soro_add_test(errors_tests test_error_catalogue.cpp)
add_dependencies(errors_tests soro_app soro_bad_plugin_1 soro_bad_plugin_2 soro_bad_plugin_3)
