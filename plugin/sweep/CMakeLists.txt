target_sources(soro PRIVATE
  DesignMetrics.cpp
  Expression.cpp
  SweepFile.cpp
  SweepResults.cpp
  SweepRunner.cpp
)
