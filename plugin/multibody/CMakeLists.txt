target_sources(soro PRIVATE
  Joint.cpp
  PrescribedMotion.cpp
  RigidBody.cpp
  SpringDamper.cpp
  registerComponents.cpp
)
