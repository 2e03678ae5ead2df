target_sources(soro PRIVATE
  WriteState.cpp
  registerComponents.cpp
)
