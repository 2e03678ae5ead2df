# Validation against independent references (beam theory, an eigenproblem, energy balance, Lamé's
# thick-walled vessels); each test names its reference. Figures: docs/validation.md.
soro_add_test(validation_tests test_cantilever.cpp test_dynamics.cpp test_static_newton.cpp test_pressure_lame.cpp)
