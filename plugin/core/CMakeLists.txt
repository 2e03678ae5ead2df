target_sources(soro PRIVATE
  Diagnostics.cpp
)
