target_sources(soro PRIVATE
  MeshLoader.cpp
  VTKExporter.cpp
  WriteState.cpp
  registerComponents.cpp
)
