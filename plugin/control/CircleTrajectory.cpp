#include "control/CircleTrajectory.h"

#include <cmath>

namespace soro {

std::vector<Vec3> CircleTrajectory::calcPositions(double time) const {
    // The axes (u, v) of the plane, then the point at angle theta.
    const std::string& p = plane.get();
    const int a = p[0] - 'x', b = p[1] - 'x';
    const double theta = phase.get() + 2 * M_PI * time / period.get();
    Vec3 point = center.get();
    point[a] += radius.get() * std::cos(theta);
    point[b] += radius.get() * std::sin(theta);
    return {point};
}

}  // namespace soro
