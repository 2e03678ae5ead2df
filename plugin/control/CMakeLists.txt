target_sources(soro PRIVATE
  ActuatorSchedule.cpp
  AdaptiveObserver.cpp
  CircleTrajectory.cpp
  Controller.cpp
  ControllerMonitor.cpp
  EffectorGoal.cpp
  MotionCaptureSensor.cpp
  ObserverClosedLoopController.cpp
  ObserverController.cpp
  OpenLoopController.cpp
  ParameterEstimator.cpp
  PythonController.cpp
  RigidBallDisturbance.cpp
  ServoCablePlant.cpp
  WaypointTrajectory.cpp
  registerComponents.cpp
)
