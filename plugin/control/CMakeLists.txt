target_sources(soro PRIVATE
  CircleTrajectory.cpp
  Controller.cpp
  EffectorGoal.cpp
  ObserverClosedLoopController.cpp
  ObserverController.cpp
  OpenLoopController.cpp
  WaypointTrajectory.cpp
  registerComponents.cpp
)
