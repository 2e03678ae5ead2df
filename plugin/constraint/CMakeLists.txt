target_sources(soro PRIVATE
  Actuator.cpp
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
  SurfacePressureConstraint.cpp
)
target_link_libraries(soro PRIVATE nlohmann_json::nlohmann_json)
