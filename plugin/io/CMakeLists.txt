target_sources(soro PRIVATE
  GridMesh.cpp
  LastGoodState.cpp
  MeshLoader.cpp
  OutputFiles.cpp
  VTKExporter.cpp
  WriteState.cpp
  registerComponents.cpp
)
