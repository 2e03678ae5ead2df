soro_add_test(control_tests test_control.cpp test_goals.cpp)
