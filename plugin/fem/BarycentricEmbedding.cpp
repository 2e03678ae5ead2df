#include "fem/BarycentricEmbedding.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace soro::fem {

namespace {

constexpr double kInsideTolerance = 1e-12;  // weights >= -tol count as inside

std::string describeFarPoint(int point, const Vec3& p, double distance, double maxDistance) {
    std::ostringstream s;
    s << "point " << point << " (" << p.x() << ' ' << p.y() << ' ' << p.z() << ") is " << distance
      << " mm from the mesh (maxDistance " << maxDistance << " mm)";
    return s.str();
}

std::vector<Vec3> toPoints(const Eigen::Ref<const Eigen::VectorXd>& x) {
    if (x.size() % 3 != 0)
        throw std::invalid_argument("BarycentricEmbedding: parent rest position vector size " +
                                    std::to_string(x.size()) + " is not a multiple of 3");
    std::vector<Vec3> p(x.size() / 3);
    for (std::size_t i = 0; i < p.size(); ++i) p[i] = x.segment<3>(3 * i);
    return p;
}

// Rest geometry of one tetrahedron: corners, inverse edge matrix, bounding box.
struct TetGeometry {
    std::array<Vec3, 4> X;
    Mat3 DmInv;
    Vec3 lo, hi;

    // Barycentric (affine) coordinates of p: w_1..3 = Dm^-1 (p - X_0), w_0 = 1 - w_1 - w_2 - w_3.
    Eigen::Vector4d calcWeights(const Vec3& p) const {
        const Vec3 w = DmInv * (p - X[0]);
        return Eigen::Vector4d(1 - w.sum(), w.x(), w.y(), w.z());
    }
};

double distanceToSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 ab = b - a;
    const double s = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    return (p - (a + s * ab)).norm();
}

double distanceToTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    // Project on the plane; if the projection is inside the triangle the distance is the height.
    const Vec3 n = (b - a).cross(c - a);
    const double nn = n.squaredNorm();
    const double h = (p - a).dot(n) / nn;
    const Vec3 q = p - h * n;
    const double wa = (c - b).cross(q - b).dot(n) / nn;
    const double wb = (a - c).cross(q - c).dot(n) / nn;
    if (wa >= 0 && wb >= 0 && wa + wb <= 1) return std::abs(h) * std::sqrt(nn);
    // Otherwise the closest point is on an edge.
    return std::min({distanceToSegment(p, a, b), distanceToSegment(p, b, c), distanceToSegment(p, c, a)});
}

// Distance from p to the solid tetrahedron, given p's weights in it. The closest point of a convex
// polytope seen from outside lies on a face whose plane separates p from the solid, i.e. a face
// opposite a corner with negative weight.
double distanceToTet(const TetGeometry& g, const Vec3& p, const Eigen::Vector4d& w) {
    if (w.minCoeff() >= -kInsideTolerance) return 0;
    double d = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 4; ++a)
        if (w[a] < 0) d = std::min(d, distanceToTriangle(p, g.X[(a + 1) % 4], g.X[(a + 2) % 4], g.X[(a + 3) % 4]));
    return d;
}

double distanceToBox(const Vec3& p, const Vec3& lo, const Vec3& hi) {
    return (lo - p).cwiseMax(p - hi).cwiseMax(0.0).norm();
}

// Uniform grid over the mesh bounding box; each cell lists the tetrahedra whose (slightly
// enlarged) bounding box overlaps it, in increasing index.
class TetGrid {
public:
    TetGrid(const std::vector<TetGeometry>& tets, double tolerance) : stamp_(tets.size(), -1) {
        lo_ = tets[0].lo;
        Vec3 hi = tets[0].hi;
        for (const auto& g : tets) {
            lo_ = lo_.cwiseMin(g.lo);
            hi = hi.cwiseMax(g.hi);
        }
        // Cell edge h such that the box holds about one cell per tetrahedron (at most 128 a side).
        const Vec3 extent = (hi - lo_).cwiseMax(tolerance);
        const double h = std::cbrt(extent.prod() / static_cast<double>(tets.size()));
        for (int c = 0; c < 3; ++c) dims_[c] = std::clamp(static_cast<int>(std::ceil(extent[c] / h)), 1, 128);
        cellSize_ = extent.cwiseQuotient(dims_.cast<double>());
        cells_.resize(static_cast<std::size_t>(dims_.prod()));
        for (std::size_t e = 0; e < tets.size(); ++e)
            forEachCell(tets[e].lo.array() - tolerance, tets[e].hi.array() + tolerance,
                        [&](std::vector<int>& cell) { cell.push_back(static_cast<int>(e)); });
    }

    // Calls visit(e) once for each tetrahedron listed in a cell overlapping the box [lo, hi].
    template <class Visit>
    void forEachTetIn(const Vec3& lo, const Vec3& hi, Visit&& visit) {
        ++query_;
        forEachCell(lo, hi, [&](const std::vector<int>& cell) {
            for (int e : cell)
                if (stamp_[e] != query_) {
                    stamp_[e] = query_;
                    visit(e);
                }
        });
    }

private:
    Eigen::Vector3i cellOf(const Vec3& p) const {
        Eigen::Vector3i c;
        for (int k = 0; k < 3; ++k) {
            // Clamp in double first: p may be far away or infinite.
            const double u = std::clamp((p[k] - lo_[k]) / cellSize_[k], 0.0, dims_[k] - 1.0);
            c[k] = static_cast<int>(u);
        }
        return c;
    }
    template <class Fn>
    void forEachCell(const Vec3& lo, const Vec3& hi, Fn&& fn) {
        const Eigen::Vector3i a = cellOf(lo), b = cellOf(hi);
        for (int k = a.z(); k <= b.z(); ++k)
            for (int j = a.y(); j <= b.y(); ++j)
                for (int i = a.x(); i <= b.x(); ++i) fn(cells_[i + dims_.x() * (j + dims_.y() * k)]);
    }

    Vec3 lo_, cellSize_;
    Eigen::Vector3i dims_;
    std::vector<std::vector<int>> cells_;
    std::vector<int> stamp_;  // last query that visited each tetrahedron
    int query_ = 0;
};

}  // namespace

EmbeddingError::EmbeddingError(int point, const Vec3& position, double distance, double maxDistance)
    : std::invalid_argument(describeFarPoint(point, position, distance, maxDistance)),
      point_(point),
      position_(position),
      distance_(distance) {}

BarycentricEmbedding::BarycentricEmbedding(const Eigen::Ref<const Eigen::VectorXd>& parentRest,
                                           const std::vector<Tet>& tetrahedra, const std::vector<Vec3>& childRest,
                                           double maxDistance, OutsideRule outsideRule)
    : BarycentricEmbedding(toPoints(parentRest), tetrahedra, childRest, maxDistance, outsideRule) {}

BarycentricEmbedding::BarycentricEmbedding(const std::vector<Vec3>& parentRest, const std::vector<Tet>& tetrahedra,
                                           const std::vector<Vec3>& childRest, double maxDistance,
                                           OutsideRule outsideRule)
    : numParentNodes_(static_cast<int>(parentRest.size())) {
    if (!(maxDistance >= 0))
        throw std::invalid_argument("BarycentricEmbedding: maxDistance must be >= 0 mm (got " +
                                    std::to_string(maxDistance) + ")");
    if (childRest.empty()) return;
    if (tetrahedra.empty())
        throw std::invalid_argument("BarycentricEmbedding: the mesh has no tetrahedra to embed " +
                                    std::to_string(childRest.size()) + " points in");

    // Rest geometry of every tetrahedron (checked: indices in range, not degenerate).
    std::vector<TetGeometry> geom(tetrahedra.size());
    for (std::size_t e = 0; e < tetrahedra.size(); ++e) {
        TetGeometry& g = geom[e];
        for (int a = 0; a < 4; ++a) {
            const int node = tetrahedra[e][a];
            if (node < 0 || node >= numParentNodes_)
                throw std::invalid_argument("BarycentricEmbedding: tetrahedron " + std::to_string(e) +
                                            " has node index " + std::to_string(node) + " outside [0, " +
                                            std::to_string(numParentNodes_) + ")");
            g.X[a] = parentRest[node];
        }
        Mat3 Dm;
        for (int a = 0; a < 3; ++a) Dm.col(a) = g.X[a + 1] - g.X[0];
        const double scale = Dm.colwise().norm().maxCoeff();
        if (!(std::abs(Dm.determinant()) > 1e-12 * scale * scale * scale))
            throw std::invalid_argument("BarycentricEmbedding: tetrahedron " + std::to_string(e) + " is degenerate");
        g.DmInv = Dm.inverse();
        g.lo = g.X[0].cwiseMin(g.X[1]).cwiseMin(g.X[2]).cwiseMin(g.X[3]);
        g.hi = g.X[0].cwiseMax(g.X[1]).cwiseMax(g.X[2]).cwiseMax(g.X[3]);
    }
    Vec3 meshLo = geom[0].lo, meshHi = geom[0].hi;
    for (const auto& g : geom) {
        meshLo = meshLo.cwiseMin(g.lo);
        meshHi = meshHi.cwiseMax(g.hi);
    }
    const double boxTolerance = 1e-9 * (meshHi - meshLo).norm();
    TetGrid grid(geom, boxTolerance);

    const std::size_t m = childRest.size();
    tet_.resize(m);
    tetIndex_.resize(m);
    weights_.resize(m);
    distance_.resize(m);
    for (std::size_t i = 0; i < m; ++i) {
        const Vec3& p = childRest[i];
        if (!p.allFinite())
            throw std::invalid_argument("BarycentricEmbedding: point " + std::to_string(i) + " is not finite");
        int best = -1;
        Eigen::Vector4d bestW;
        double bestDistance = std::numeric_limits<double>::infinity();
        // Inside: among the tetrahedra containing p, the one with the largest smallest weight.
        double bestMinWeight = 0;
        grid.forEachTetIn(p, p, [&](int e) {
            const Eigen::Vector4d w = geom[e].calcWeights(p);
            const double minW = w.minCoeff();
            if (minW < -kInsideTolerance) return;
            if (best < 0 || minW > bestMinWeight || (minW == bestMinWeight && e < best)) {
                best = e;
                bestW = w;
                bestMinWeight = minW;
                bestDistance = 0;
            }
        });
        // Outside: the nearest tetrahedron within maxDistance (bounding boxes bound the distance from below).
        const auto considerNearest = [&](int e) {
            const double lowerBound = distanceToBox(p, geom[e].lo, geom[e].hi);
            if (lowerBound > bestDistance) return;
            const Eigen::Vector4d w = geom[e].calcWeights(p);
            const double d = distanceToTet(geom[e], p, w);
            // (the first candidate may lie at exactly maxDistance)
            if (d < bestDistance || (d == bestDistance && (best < 0 || e < best))) {
                best = e;
                bestW = w;
                bestDistance = d;
            }
        };
        if (best < 0) {
            bestDistance = maxDistance;
            const Vec3 reach = Vec3::Constant(maxDistance + boxTolerance);
            grid.forEachTetIn(p - reach, p + reach, considerNearest);
        }
        // Nothing within reach: scan everything for the distance to report.
        if (best < 0) {
            bestDistance = std::numeric_limits<double>::infinity();
            for (int e = 0; e < static_cast<int>(geom.size()); ++e) considerNearest(e);
            throw EmbeddingError(static_cast<int>(i), p, bestDistance, maxDistance);
        }
        // SOFA's rule for a point outside the mesh: the tetrahedron with the nearest centroid.
        if (bestDistance > 0 && outsideRule == OutsideRule::NearestCentroid) {
            double nearest = std::numeric_limits<double>::infinity();
            for (int e = 0; e < static_cast<int>(geom.size()); ++e) {
                const Vec3 centroid = 0.25 * (geom[e].X[0] + geom[e].X[1] + geom[e].X[2] + geom[e].X[3]);
                const double d2 = (p - centroid).squaredNorm();
                if (d2 < nearest) {
                    nearest = d2;
                    best = e;
                }
            }
            bestW = geom[best].calcWeights(p);
        }
        tet_[i] = tetrahedra[best];
        tetIndex_[i] = best;
        weights_[i] = bestW;
        distance_[i] = bestDistance;
    }
}

void BarycentricEmbedding::checkParentSize(Eigen::Index size) const {
    if (size != 3 * static_cast<Eigen::Index>(numParentNodes_))
        throw std::invalid_argument("BarycentricEmbedding: parent vector has size " + std::to_string(size) +
                                    ", expected 3 x " + std::to_string(numParentNodes_) + " nodes");
}

Vec3 BarycentricEmbedding::mapPoint(int i, const Eigen::Ref<const Eigen::VectorXd>& x) const {
    checkParentSize(x.size());
    const Tet& t = tet_[i];
    const Eigen::Vector4d& w = weights_[i];
    return w[0] * x.segment<3>(3 * t[0]) + w[1] * x.segment<3>(3 * t[1]) + w[2] * x.segment<3>(3 * t[2]) +
           w[3] * x.segment<3>(3 * t[3]);
}

void BarycentricEmbedding::mapPositions(const Eigen::Ref<const Eigen::VectorXd>& x, std::vector<Vec3>& out) const {
    checkParentSize(x.size());
    out.resize(tet_.size());
    for (int i = 0; i < getNumPoints(); ++i) out[i] = mapPoint(i, x);
}

void BarycentricEmbedding::checkChildRows(const Eigen::Ref<const Eigen::MatrixXd>& rowsOnChild) const {
    if (rowsOnChild.cols() != 3 * static_cast<Eigen::Index>(tet_.size()))
        throw std::invalid_argument("BarycentricEmbedding: rows on the child points have " +
                                    std::to_string(rowsOnChild.cols()) + " columns, expected 3 x " +
                                    std::to_string(tet_.size()) + " points");
}

template <class Add>
void BarycentricEmbedding::forEachParentTerm(const Eigen::Ref<const Eigen::MatrixXd>& rowsOnChild, Add&& add) const {
    // (h J)_{n_a c} = sum_i w_ia h_{ic}: each child DOF spreads over the 4 nodes of its tetrahedron.
    for (Eigen::Index r = 0; r < rowsOnChild.rows(); ++r)
        for (int i = 0; i < getNumPoints(); ++i)
            for (int c = 0; c < 3; ++c) {
                const double h = rowsOnChild(r, 3 * i + c);
                if (h == 0) continue;
                for (int a = 0; a < 4; ++a)
                    if (weights_[i][a] != 0) add(r, 3 * tet_[i][a] + c, weights_[i][a] * h);
            }
}

void BarycentricEmbedding::addTransposedRows(const Eigen::Ref<const Eigen::MatrixXd>& rowsOnChild,
                                             Eigen::Ref<Eigen::MatrixXd> rowsOnParent) const {
    checkChildRows(rowsOnChild);
    checkParentSize(rowsOnParent.cols());
    if (rowsOnParent.rows() != rowsOnChild.rows())
        throw std::invalid_argument("BarycentricEmbedding: " + std::to_string(rowsOnChild.rows()) +
                                    " rows on the child points but " + std::to_string(rowsOnParent.rows()) +
                                    " on the parent");
    forEachParentTerm(rowsOnChild, [&](Eigen::Index r, Eigen::Index dof, double v) { rowsOnParent(r, dof) += v; });
}

Eigen::SparseMatrix<double, Eigen::RowMajor> BarycentricEmbedding::calcTransposedRows(
    const Eigen::Ref<const Eigen::MatrixXd>& rowsOnChild) const {
    checkChildRows(rowsOnChild);
    std::vector<Eigen::Triplet<double>> terms;
    forEachParentTerm(rowsOnChild, [&](Eigen::Index r, Eigen::Index dof, double v) { terms.emplace_back(r, dof, v); });
    Eigen::SparseMatrix<double, Eigen::RowMajor> rows(rowsOnChild.rows(), 3 * static_cast<Eigen::Index>(numParentNodes_));
    rows.setFromTriplets(terms.begin(), terms.end());  // sums the terms of nodes shared by several points
    return rows;
}

}  // namespace soro::fem
