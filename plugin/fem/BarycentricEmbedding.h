#pragma once
// Child points embedded in a tetrahedral mesh with fixed barycentric weights: the numerics of
// SOFA's BarycentricMapping (numerics layer, no Simbody). Used to carry cable points, effector
// points and visual models with a soft body.
//
// Each child point i is bound at rest to one tetrahedron t(i) = (n0..n3) with weights w_i (sum 1):
//   X_i = sum_a w_ia X_{n_a}          (rest, mm)        p_i(x) = sum_a w_ia x_{n_a}   (current)
// The map x -> p is linear, so its Jacobian J = dp/dx (3m x 3n) is constant: the 3x3 block
// (i, n_a) is w_ia I. A constraint row h on the child DOFs (Eq. 4-5 of the seed paper: the rows of
// H_a and H_e are written on the cable/effector points) becomes h J on the mesh nodes.
//
// Binding (at construction, from the rest shape):
//   - a point inside a tetrahedron (all weights >= -1e-12, so a point on a face or an edge counts
//     as inside) uses it; where several contain it (shared faces, edges, nodes) the one whose
//     smallest weight is largest, then the lowest index;
//   - a point outside every tetrahedron is bound, with extrapolated weights (still sum 1, some
//     negative; extrapolation is affine, so affine motions of that tetrahedron are still followed
//     exactly), by one of two rules (OutsideRule):
//       NearestCentroid (SOFA's BarycentricMapping on a MeshTopology, the default): the
//         tetrahedron whose centroid is nearest (squared Euclidean distance, lowest index on ties);
//       NearestTetrahedron: the tetrahedron nearest as a solid (smallest Euclidean distance from
//         the point to it), the one whose extrapolation is shortest;
//   - if the point's distance to the mesh (to the nearest tetrahedron as a solid, whatever the
//     rule) exceeds maxDistance, EmbeddingError is thrown.
// Search: a uniform grid over the mesh bounding box (about one tetrahedron per cell), each cell
// listing the tetrahedra whose bounding box overlaps it. Inside test: the tetrahedra of the
// point's cell. Outside: the tetrahedra listed in the cells within maxDistance of the point (the
// exact distance is computed only for those whose bounding box is closer than the best so far);
// only when nothing lies within maxDistance are all tetrahedra scanned, to report the distance.
// NearestCentroid then scans the centroids of all tetrahedra for each outside point (O(tetrahedra)
// per outside point: ~10 us per point on a 4200-tet mesh).
// Cost: building the grid (~ 20 cell entries per tetrahedron) plus, per point, the tetrahedra of
// a few cells; measured 10-20 ms for 1000 points (some outside) on a 4200-tet mesh.
#include "fem/ForceField.h"

#include <Eigen/SparseCore>
#include <stdexcept>
#include <vector>

namespace soro::fem {

// A child point farther than maxDistance from every tetrahedron. The message reads
//   "point 2 (0 97 45) is 42.1 mm from the mesh (maxDistance 5 mm)".
class EmbeddingError : public std::invalid_argument {
public:
    EmbeddingError(int point, const Vec3& position, double distance, double maxDistance);
    int getPoint() const { return point_; }              // index of the child point
    const Vec3& getPosition() const { return position_; }  // its rest position (mm)
    double getDistance() const { return distance_; }     // distance to the nearest tetrahedron (mm)

private:
    int point_;
    Vec3 position_;
    double distance_;
};

class BarycentricEmbedding {
public:
    enum class OutsideRule { NearestCentroid, NearestTetrahedron };

    // parentRest: rest positions of the mesh nodes (n of them, mm); tetrahedra: node indices (any
    // orientation); childRest: the points to embed (m, mm); maxDistance >= 0 (mm, may be infinite).
    // Throws EmbeddingError for a point too far from the mesh, std::invalid_argument for a node
    // index out of range, a degenerate tetrahedron (|6V| <= 1e-12 edge^3), an empty mesh with child
    // points, a negative or NaN maxDistance, or a flat vector whose size is not a multiple of 3.
    BarycentricEmbedding(const std::vector<Vec3>& parentRest, const std::vector<Tet>& tetrahedra,
                         const std::vector<Vec3>& childRest, double maxDistance,
                         OutsideRule outsideRule = OutsideRule::NearestCentroid);
    BarycentricEmbedding(const Eigen::Ref<const Eigen::VectorXd>& parentRest, const std::vector<Tet>& tetrahedra,
                         const std::vector<Vec3>& childRest, double maxDistance,
                         OutsideRule outsideRule = OutsideRule::NearestCentroid);

    int getNumPoints() const { return static_cast<int>(tet_.size()); }    // m
    int getNumParentNodes() const { return numParentNodes_; }             // n
    const Tet& getTetrahedron(int i) const { return tet_[i]; }             // node indices of t(i)
    const Eigen::Vector4d& getWeights(int i) const { return weights_[i]; }  // w_i, sum 1
    int getTetrahedronIndex(int i) const { return tetIndex_[i]; }          // index of t(i) in the mesh
    double getDistance(int i) const { return distance_[i]; }              // rest distance to the mesh, 0 inside (mm)

    // p_i = sum_a w_ia x_{n_a}. x is 3n (node-major). Linear, so it maps velocities and
    // displacements too. Throws std::invalid_argument if x is not 3n long.
    Vec3 mapPoint(int i, const Eigen::Ref<const Eigen::VectorXd>& x) const;
    // All m points (out is resized).
    void mapPositions(const Eigen::Ref<const Eigen::VectorXd>& x, std::vector<Vec3>& out) const;

    // rowsOnParent += rowsOnChild J: each row h (r x 3m, columns = child DOFs, node-major) is
    // moved to the mesh DOFs (r x 3n) by J^T. Throws std::invalid_argument on a size mismatch.
    void addTransposedRows(const Eigen::Ref<const Eigen::MatrixXd>& rowsOnChild,
                           Eigen::Ref<Eigen::MatrixXd> rowsOnParent) const;
    // The same product as a sparse r x 3n matrix (at most 12 entries per nonzero child point per row).
    Eigen::SparseMatrix<double, Eigen::RowMajor> calcTransposedRows(
        const Eigen::Ref<const Eigen::MatrixXd>& rowsOnChild) const;

private:
    void checkParentSize(Eigen::Index size) const;
    void checkChildRows(const Eigen::Ref<const Eigen::MatrixXd>& rowsOnChild) const;
    // Calls add(row, parentDof, value) for each nonzero term of rowsOnChild J.
    template <class Add>
    void forEachParentTerm(const Eigen::Ref<const Eigen::MatrixXd>& rowsOnChild, Add&& add) const;

    int numParentNodes_ = 0;
    std::vector<Tet> tet_;                  // per child point
    std::vector<int> tetIndex_;             // per child point
    std::vector<Eigen::Vector4d> weights_;  // per child point
    std::vector<double> distance_;          // per child point (mm)
};

}  // namespace soro::fem
