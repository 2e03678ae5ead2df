target_sources(soro PRIVATE
  BarycentricMapping.cpp
  CableBase.cpp
  ConstraintPoints.cpp
  ConstraintSolver.cpp
  PositionEffector.cpp
  registerComponents.cpp
)
