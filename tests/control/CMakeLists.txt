soro_add_test(control_tests test_control.cpp test_goals.cpp test_sampling.cpp)
soro_add_test(plant_tests test_plant.cpp)
soro_add_test(controller_monitor_tests test_controller_monitor.cpp)
soro_add_test(ball_tests test_ball.cpp)
