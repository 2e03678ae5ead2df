# Validation against independent references (beam theory, an eigenproblem, energy balance); each
# test names its reference. Figures: docs/validation.md.
soro_add_test(validation_tests test_cantilever.cpp test_dynamics.cpp test_static_newton.cpp)
