# sweep_tests: sweep files, expressions, design metrics against the finite-difference Jacobian,
# threaded / MPI / killed-and-resumed runs of soro sweep (tests/sweep/SweepBeam.h).
soro_add_test(sweep_tests test_expression.cpp test_sweep_file.cpp test_design_metrics.cpp test_sweep_run.cpp)
add_dependencies(sweep_tests soro_app)
# plot_sweep: plugin/app/plot_sweep.py on synthetic sweep CSVs (figures, Pareto front, input errors).
add_test(NAME plot_sweep COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_sweep.py ${PROJECT_SOURCE_DIR}/plugin/app/plot_sweep.py)
