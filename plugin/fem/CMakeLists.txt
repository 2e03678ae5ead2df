# soro_fem: tetrahedral force fields and masses (pure numerics: Eigen only, built with NDEBUG).
soro_numerics_library(soro_fem
  BoxMesh.cpp
  CavityVolume.cpp
  Material.cpp
  TetElements.cpp
  TetForceField.cpp
  LinearTetrahedronFEM.cpp
  CorotationalTetrahedronFEM.cpp
  HyperelasticTetrahedronFEM.cpp
  TetMass.cpp
  SparseAssembler.cpp
  CholmodSolver.cpp
  CholmodOpenMP.cpp
  ScaledForceField.cpp
  SoftBodyModel.cpp
  StaticNewton.cpp
  ImplicitEuler.cpp
  Continuation.cpp
  BarycentricEmbedding.cpp
  CableGeometry.cpp
  BoxQP.cpp
  Stability.cpp
  Actuation.cpp
  Compliance.cpp
  PseudoInverse.cpp
  Gmres.cpp
)
# CHOLMOD stays private: no soro_fem header includes cholmod.h (CholmodSolver is a pimpl).
target_link_libraries(soro_fem PRIVATE soro_cholmod ${CMAKE_DL_LIBS})
