target_sources(soro PRIVATE
  MeshLoader.cpp
  WriteState.cpp
  registerComponents.cpp
)
