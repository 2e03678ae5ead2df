soro_add_test(core_tests test_cli.cpp test_diagnostics.cpp test_scene.cpp test_simbody_smoke.cpp)
add_dependencies(core_tests soro_app)
