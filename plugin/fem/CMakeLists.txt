# soro_fem: tetrahedral force fields and masses (pure numerics: Eigen only, built with NDEBUG).
soro_numerics_library(soro_fem
  BoxMesh.cpp
  Material.cpp
  TetElements.cpp
  TetForceField.cpp
  LinearTetrahedronFEM.cpp
  CorotationalTetrahedronFEM.cpp
  HyperelasticTetrahedronFEM.cpp
  TetMass.cpp
)
