target_sources(soro PRIVATE
  MultibodyIntegrator.cpp
  Simulation.cpp
  registerComponents.cpp
)
