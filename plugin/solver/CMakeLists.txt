target_sources(soro PRIVATE
  MultibodyIntegrator.cpp
  Simulation.cpp
  SoftBodySolver.cpp
  SoftBodySolvers.cpp
  registerComponents.cpp
)
