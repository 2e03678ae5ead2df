target_sources(soro PRIVATE
  BodyForceFields.cpp
  BoundaryConditions.cpp
  Masses.cpp
  MechanicalObject.cpp
  MeshTopology.cpp
  TetrahedronFEMForceField.cpp
  registerComponents.cpp
)
