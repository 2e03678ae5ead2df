#pragma once
// Shared fixtures of the sparse assembly and solver tests: random SPD element blocks on a box mesh
// and an independent dense assembly of the same blocks.
#include "fem/BoxMesh.h"
#include "fem/SparseAssembler.h"

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <random>

namespace soro::fem::test {

// Random symmetric positive definite 12x12 blocks: R^T R + I / 10, R uniform in [-1, 1].
inline std::vector<Mat12> randomSpdBlocks(std::size_t count, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    std::vector<Mat12> blocks(count);
    for (Mat12& Ke : blocks) {
        Mat12 R = Mat12::NullaryExpr([&] { return uniform(rng); });
        Ke = R.transpose() * R + 0.1 * Mat12::Identity();
    }
    return blocks;
}

inline Eigen::VectorXd randomVector(int n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    return Eigen::VectorXd::NullaryExpr(n, [&] { return uniform(rng); });
}

// Reference: dense 3n x 3n sum of the element blocks, then the fixed-DOF convention of
// SparseAssembler.h (row and column zero, diagonal 1).
inline Eigen::MatrixXd denseAssembly(int nodeCount, const std::vector<Tet>& tets, const std::vector<Mat12>& blocks,
                                     const std::vector<int>& fixedDofs = {}) {
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(3 * nodeCount, 3 * nodeCount);
    for (std::size_t e = 0; e < tets.size(); ++e)
        for (int a = 0; a < 4; ++a)
            for (int b = 0; b < 4; ++b) D.block<3, 3>(3 * tets[e][a], 3 * tets[e][b]) += blocks[e].block<3, 3>(3 * a, 3 * b);
    for (int d : fixedDofs) {
        D.row(d).setZero();
        D.col(d).setZero();
        D(d, d) = 1.0;
    }
    return D;
}

// setZero, then every block through the ElementMatrixSink interface in mesh order.
inline void assembleBlocks(SparseAssembler& A, const std::vector<Tet>& tets, const std::vector<Mat12>& blocks) {
    A.setZero();
    for (std::size_t e = 0; e < tets.size(); ++e) A.addElementMatrix(tets[e], blocks[e]);
}

// The full symmetric matrix held by an assembler.
inline Eigen::SparseMatrix<double> fullMatrix(const SparseAssembler& A) {
    return Eigen::SparseMatrix<double>(A.getUpperView().selfadjointView<Eigen::Upper>());
}

// DOFs of the nodes on the face x = 0 (all three components).
inline std::vector<int> clampedDofsAtXZero(const TetMesh& mesh) {
    std::vector<int> dofs;
    for (std::size_t i = 0; i < mesh.points.size(); ++i)
        if (mesh.points[i].x() == 0.0)
            for (int c = 0; c < 3; ++c) dofs.push_back(3 * static_cast<int>(i) + c);
    return dofs;
}

}  // namespace soro::fem::test
