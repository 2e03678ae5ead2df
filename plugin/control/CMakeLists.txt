target_sources(soro PRIVATE
  ActuatorSchedule.cpp
  CircleTrajectory.cpp
  Controller.cpp
  ControllerMonitor.cpp
  EffectorGoal.cpp
  MotionCaptureSensor.cpp
  ObserverClosedLoopController.cpp
  ObserverController.cpp
  OpenLoopController.cpp
  PythonController.cpp
  RigidBallDisturbance.cpp
  ServoCablePlant.cpp
  WaypointTrajectory.cpp
  registerComponents.cpp
)
