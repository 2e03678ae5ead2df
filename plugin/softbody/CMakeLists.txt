target_sources(soro PRIVATE
  BoundaryConditions.cpp
  Masses.cpp
  MechanicalObject.cpp
  MeshTopology.cpp
  TetrahedronFEMForceField.cpp
  registerComponents.cpp
)
