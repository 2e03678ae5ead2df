#pragma once
// A goal through waypoints read from a CSV file: one line per waypoint, "t,x,y,z" (s, mm, World),
// times strictly increasing. Blank lines and lines starting with '#' are skipped; the first other
// line may be a header (e.g. "t,x,y,z") when it is not numeric. The goal is linearly interpolated
// between waypoints, holds the first one before its time and the last one after its time. One point.
// A relative `file` is relative to the scene file. Bad files stop the load with the CSV file and
// line: "WaypointTrajectory 'path': attribute 'file': path.csv:4: expected 4 numbers t,x,y,z, got 3".
#include "control/Goal.h"

namespace soro {

class WaypointTrajectory : public Goal {
public:
    Attr<std::string> file{this, "file", "", "", "CSV file of waypoints t,x,y,z (s, mm), times increasing; relative to the scene file",
                           Check().required()};

    void init(Scene& scene) override;
    int getPointCount() const override { return 1; }
    std::vector<Vec3> calcPositions(double time) const override;
    const std::vector<double>& getTimes() const { return times_; }
    const std::vector<Vec3>& getWaypoints() const { return points_; }
    std::string getResolvedPath() const;

private:
    std::vector<double> times_;
    std::vector<Vec3> points_;
};

}  // namespace soro
