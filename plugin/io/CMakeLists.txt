target_sources(soro PRIVATE
  GridMesh.cpp
  LastGoodState.cpp
  MeshLoader.cpp
  VTKExporter.cpp
  WriteState.cpp
  registerComponents.cpp
)
