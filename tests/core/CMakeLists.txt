soro_add_test(core_tests test_diagnostics.cpp test_scene.cpp test_simbody_smoke.cpp)
