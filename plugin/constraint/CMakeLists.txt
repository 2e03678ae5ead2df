target_sources(soro PRIVATE
  BarycentricMapping.cpp
  CableBase.cpp
  ConstraintMonitor.cpp
  ConstraintPoints.cpp
  ConstraintSolver.cpp
  ConstraintStep.cpp
  CoupledNewton.cpp
  FactorReuse.cpp
  JacobianAnalysis.cpp
  PositionEffector.cpp
  registerComponents.cpp
)
target_link_libraries(soro PRIVATE nlohmann_json::nlohmann_json)
