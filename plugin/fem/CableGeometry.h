#pragma once
// The geometry of a cable, shared by every cable component (the displacement/force actuator,
// the inverse actuator, the cable sensor): its length and its constraint row (numerics layer).
//
// The cable runs through the points p_0..p_k (mm), ordered from the pulled end to the anchored
// end; p_0 is where it leaves the body. With a fixed pull point P (world, mm) the free segment from
// P to p_0 counts too:
//   L(p) = |P - p_0| + sum_{i=0}^{k-1} |p_{i+1} - p_i|        (without P: the sum only)   (mm)
// Intermediate points are frictionless via points: the cable slides through them, which is just
// this formula. The actuator displacement is the shortening
//   delta_a = L0 - L(p)          (mm, positive = pulled; L0 the rest length)
// and its constraint row on the cable points (Eq. 4-5 of the seed paper; the barycentric mapping
// moves it to the mesh nodes) is, with u_s the unit vector of segment s in cable order,
//   H = -dL/dp,    dL/dp_i = u_{i-1} - u_i      (u_{-1} = (p_0 - P)/|p_0 - P|, u_{-1} = u_k = 0 when absent)
// H is dimensionless (mm/mm); a tension lambda (mN) applies the forces H^T lambda on the points:
// lambda (u_i - u_{i-1}) on p_i, i.e. each point is pulled towards its neighbours along the cable.
//
// A segment of (near) zero length has no direction: calcLength and calcRow throw
// std::invalid_argument "the pull point coincides with point 0" or "points 2 and 3 coincide"
// (length <= 1e-12 (1 + |a| + |b|) mm).
#include "fem/ForceField.h"

#include <optional>
#include <vector>

namespace soro::fem {

class CableGeometry {
public:
    // numPoints = k + 1 >= 1 with a pull point, >= 2 without (else std::invalid_argument).
    CableGeometry(std::optional<Vec3> pullPoint, int numPoints);

    int getNumPoints() const { return numPoints_; }
    const std::optional<Vec3>& getPullPoint() const { return pullPoint_; }

    // L(p), mm. points must hold getNumPoints() points.
    double calcLength(const std::vector<Vec3>& points) const;
    // delta_a = L0 - L(p), mm.
    double calcShortening(double restLength, const std::vector<Vec3>& points) const {
        return restLength - calcLength(points);
    }
    // rowOnPoints = H = -dL/dp, 3(k+1) entries (point-major), overwritten.
    void calcRow(const std::vector<Vec3>& points, Eigen::Ref<Eigen::VectorXd> rowOnPoints) const;
    // d2L/dp2 (3(k+1) square, point-major, overwritten): per segment a -> b of length l with
    // u = (b - a)/l, the block (I - u u^T)/l on (b, b) and (a, a), its negative on (a, b) and (b, a)
    // (the pull point is fixed). lambda d2L/dp2 is the geometric stiffness of a cable of tension lambda.
    void calcLengthHessian(const std::vector<Vec3>& points, Eigen::Ref<Eigen::MatrixXd> hessian) const;

private:
    // Calls segment(a, b, iA, iB, |b - a|) for each segment a -> b in cable order (iA = -1 for the
    // pull point), after checking the number of points; throws on a zero-length segment.
    template <class Segment>
    void forEachSegment(const std::vector<Vec3>& points, Segment&& segment) const;

    std::optional<Vec3> pullPoint_;
    int numPoints_;
};

}  // namespace soro::fem
