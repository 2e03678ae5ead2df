soro_add_numerics_test(fem_tests soro_fem
  test_derivatives.cpp
  test_corotational_sofa.cpp
  test_positive_stiffness.cpp
  test_force_fields.cpp
  test_patch.cpp
  test_mass.cpp
  test_sparse_assembler.cpp
  test_sparse_solver.cpp
  test_barycentric.cpp
  test_cable.cpp
  test_boxqp.cpp
  test_stability.cpp
  test_newton.cpp
  test_constraint_math.cpp
  test_exact_jacobian.cpp
  test_cavity_volume.cpp
)
# test_sparse_solver.cpp calls libgomp directly (a parallel region that is not CHOLMOD's).
target_link_libraries(fem_tests PRIVATE gomp)
# test_corotational_sofa.cpp reads the SoftRobots Trunk mesh.
target_link_libraries(fem_tests PRIVATE soro_mesh)
