#pragma once
// A goal moving on a circle (the tracking experiments of the seed paper, Sec. IV):
//   p(t) = center + radius (cos(theta) u + sin(theta) v),   theta = phase + 2 pi t / period
// with (u, v) the axes named by `plane`, first u then v: "xy" turns from +x toward +y, "yx" from
// +y toward +x (the other way round), and so on. The paper's tracking goal
// [2 + 20 sin(t/5), -122 + 20 cos(t/5), 150] mm is center="2 -122 150" radius="20"
// period="31.4159" (2 pi 5 s) plane="yx" phase="0". One point.
#include "control/Goal.h"

namespace soro {

class CircleTrajectory : public Goal {
public:
    Attr<Vec3> center{this, "center", Vec3::Zero(), "mm", "Centre of the circle (World)", Check().required()};
    Attr<double> radius{this, "radius", 0.0, "mm", "Radius of the circle", Check().required().nonNegative()};
    Attr<double> period{this, "period", 1.0, "s", "Time of one turn", Check().required().positive()};
    Attr<std::string> plane{this, "plane", "xy", "", "Plane and direction of the circle: xy turns from +x (at phase 0) toward +y; also yx, yz, zy, zx, xz",
                            Check().oneOf({"xy", "yx", "yz", "zy", "zx", "xz"})};
    Attr<double> phase{this, "phase", 0.0, "rad", "Angle at t = 0, from the first axis of the plane toward the second"};

    int getPointCount() const override { return 1; }
    std::vector<Vec3> calcPositions(double time) const override;
};

}  // namespace soro
