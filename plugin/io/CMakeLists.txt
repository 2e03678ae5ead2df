target_sources(soro PRIVATE
  GridMesh.cpp
  MeshLoader.cpp
  VTKExporter.cpp
  WriteState.cpp
  registerComponents.cpp
)
