// SparseAssembler: pattern, assembly into precomputed slots, fixed DOFs and combinations, each
// checked against an independent dense assembly of the same element blocks.
#include "test_sparse_helpers.h"

#include <gtest/gtest.h>

namespace soro::fem {
namespace {

using test::assembleBlocks;
using test::denseAssembly;
using test::fullMatrix;
using test::randomSpdBlocks;

double maxAbsDiff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).cwiseAbs().maxCoeff(); }

struct BoxCase {
    TetMesh mesh = makeBoxMesh(Vec3(30, 20, 20), 3, 2, 2);
    int nodes() const { return static_cast<int>(mesh.points.size()); }
};

TEST(SparseAssembler, PatternIsSortedUpperCsc) {
    BoxCase box;
    SparseAssembler A(box.nodes(), box.mesh.tetrahedra);
    const SparseUpperView V = A.getUpperView();
    ASSERT_EQ(V.rows(), 3 * box.nodes());
    for (int c = 0; c < V.cols(); ++c) {
        const int begin = V.outerIndexPtr()[c], end = V.outerIndexPtr()[c + 1];
        ASSERT_LT(begin, end) << "column " << c << " is empty";
        EXPECT_EQ(V.innerIndexPtr()[end - 1], c) << "diagonal last in column " << c;
        for (int k = begin + 1; k < end; ++k) EXPECT_LT(V.innerIndexPtr()[k - 1], V.innerIndexPtr()[k]);
    }
    // Exactly the structural nonzeros of the upper triangle of the dense assembly.
    const Eigen::MatrixXd D = denseAssembly(box.nodes(), box.mesh.tetrahedra, randomSpdBlocks(box.mesh.tetrahedra.size(), 1));
    int expected = 0;
    for (int c = 0; c < D.cols(); ++c)
        for (int r = 0; r <= c; ++r) expected += D(r, c) != 0.0;
    EXPECT_EQ(A.nonZeros(), expected);
}

TEST(SparseAssembler, MatchesDenseAssembly) {
    BoxCase box;
    const auto blocks = randomSpdBlocks(box.mesh.tetrahedra.size(), 2);
    SparseAssembler A(box.nodes(), box.mesh.tetrahedra);
    assembleBlocks(A, box.mesh.tetrahedra, blocks);
    EXPECT_EQ(A.getSearchedElementCount(), 0);
    EXPECT_LT(maxAbsDiff(fullMatrix(A).toDense(), denseAssembly(box.nodes(), box.mesh.tetrahedra, blocks)), 1e-12);
    // Re-assembly with other values into the same pattern.
    const auto blocks2 = randomSpdBlocks(box.mesh.tetrahedra.size(), 3);
    assembleBlocks(A, box.mesh.tetrahedra, blocks2);
    EXPECT_LT(maxAbsDiff(fullMatrix(A).toDense(), denseAssembly(box.nodes(), box.mesh.tetrahedra, blocks2)), 1e-12);
}

TEST(SparseAssembler, OutOfOrderAndRepeatedPasses) {
    BoxCase box;
    const auto& tets = box.mesh.tetrahedra;
    const auto blocks = randomSpdBlocks(tets.size(), 4);
    SparseAssembler A(box.nodes(), tets);
    // Reverse order: every element misses the cursor and is found by its nodes, none is searched.
    A.setZero();
    for (std::size_t e = tets.size(); e-- > 0;) A.addElementMatrix(tets[e], blocks[e]);
    EXPECT_EQ(A.getLookedUpElementCount(), static_cast<int>(tets.size()));
    EXPECT_EQ(A.getSearchedElementCount(), 0);
    const Eigen::MatrixXd D = denseAssembly(box.nodes(), tets, blocks);
    EXPECT_LT(maxAbsDiff(fullMatrix(A).toDense(), D), 1e-12);
    // Two force fields over the same elements: the cursor restarts once, nothing is searched.
    A.setZero();
    for (int pass = 0; pass < 2; ++pass)
        for (std::size_t e = 0; e < tets.size(); ++e) A.addElementMatrix(tets[e], blocks[e]);
    EXPECT_EQ(A.getLookedUpElementCount(), 1);
    EXPECT_EQ(A.getSearchedElementCount(), 0);
    EXPECT_LT(maxAbsDiff(fullMatrix(A).toDense(), 2.0 * D), 1e-12);
}

TEST(SparseAssembler, SubsetOfTheElementsAndOtherNodeOrders) {
    // A second field on every third element (a stiffer layer): found by their nodes, one look-up
    // per run of consecutive elements; the same elements with their nodes rotated (1 2 0 3, the
    // block permuted alike) match no element as written and take the searched path. Both against
    // the dense assembly of the full pass plus the subset.
    BoxCase box;
    const auto& tets = box.mesh.tetrahedra;
    const auto blocks = randomSpdBlocks(tets.size(), 6);
    std::vector<Tet> subset, rotated;
    std::vector<Mat12> subsetBlocks, rotatedBlocks;
    const int order[4] = {1, 2, 0, 3};
    for (std::size_t e = 0; e < tets.size(); e += 3) {
        subset.push_back(tets[e]);
        subsetBlocks.push_back(blocks[e]);
        Tet t;
        Mat12 B;
        for (int a = 0; a < 4; ++a) {
            t[a] = tets[e][order[a]];
            for (int b = 0; b < 4; ++b) B.block<3, 3>(3 * a, 3 * b) = blocks[e].block<3, 3>(3 * order[a], 3 * order[b]);
        }
        rotated.push_back(t);
        rotatedBlocks.push_back(B);
    }
    const Eigen::MatrixXd expected =
        denseAssembly(box.nodes(), tets, blocks) + denseAssembly(box.nodes(), subset, subsetBlocks);
    SparseAssembler A(box.nodes(), tets);
    for (const auto* list : {&subset, &rotated}) {
        const bool isRotated = list == &rotated;
        A.setZero();
        for (std::size_t e = 0; e < tets.size(); ++e) A.addElementMatrix(tets[e], blocks[e]);
        for (std::size_t e = 0; e < list->size(); ++e) A.addElementMatrix((*list)[e], isRotated ? rotatedBlocks[e] : subsetBlocks[e]);
        EXPECT_EQ(A.getLookedUpElementCount(), isRotated ? 0 : static_cast<int>(subset.size()));
        EXPECT_EQ(A.getSearchedElementCount(), isRotated ? static_cast<int>(subset.size()) : 0);
        EXPECT_LT(maxAbsDiff(fullMatrix(A).toDense(), expected), 1e-12);
    }
}

TEST(SparseAssembler, FixedDofsAreIdentityRowsAndColumns) {
    BoxCase box;
    const auto& tets = box.mesh.tetrahedra;
    std::vector<int> fixed = test::clampedDofsAtXZero(box.mesh);
    fixed.push_back(3 * (box.nodes() - 1) + 2);  // a single component elsewhere
    fixed.push_back(fixed.front());  // duplicates are allowed
    const auto blocks = randomSpdBlocks(tets.size(), 5);
    SparseAssembler A(box.nodes(), tets, fixed);
    assembleBlocks(A, tets, blocks);
    EXPECT_LT(maxAbsDiff(fullMatrix(A).toDense(), denseAssembly(box.nodes(), tets, blocks, fixed)), 1e-12);
    EXPECT_EQ(A.getFixedDofs().size(), fixed.size() - 1);
    // A fixed column holds its diagonal only, and stays 1 through every combination.
    const SparseUpperView V = A.getUpperView();
    for (int d : A.getFixedDofs()) {
        EXPECT_TRUE(A.isFixed(d));
        EXPECT_EQ(V.outerIndexPtr()[d + 1] - V.outerIndexPtr()[d], 1);
    }
    A.scale(3.0);
    A.addIdentity(2.0);
    A.addScaled(-1.0, A);
    A.addDiagonal(Eigen::VectorXd::Constant(A.size(), 5.0));
    for (int d : A.getFixedDofs()) EXPECT_EQ(fullMatrix(A).coeff(d, d), 1.0);
}

TEST(SparseAssembler, BackwardEulerCombination) {
    BoxCase box;
    const auto& tets = box.mesh.tetrahedra;
    const std::vector<int> fixed = test::clampedDofsAtXZero(box.mesh);
    const auto kBlocks = randomSpdBlocks(tets.size(), 6), mBlocks = randomSpdBlocks(tets.size(), 7);
    SparseAssembler K(box.nodes(), tets, fixed);
    SparseAssembler M = K;  // same pattern, own values
    ASSERT_TRUE(M.sharesPatternWith(K));
    assembleBlocks(K, tets, kBlocks);
    assembleBlocks(M, tets, mBlocks);
    const Eigen::VectorXd lumped = test::randomVector(K.size(), 8).cwiseAbs();
    // A = a M + b K + c diag(m) on the free part; identity on the fixed DOFs.
    const double a = 2.5e4, b = 1.1, c = 3.0;
    K.scale(b);
    K.addScaled(a, M);
    K.addDiagonal(lumped, c);
    Eigen::MatrixXd expected = b * denseAssembly(box.nodes(), tets, kBlocks) + a * denseAssembly(box.nodes(), tets, mBlocks);
    expected.diagonal() += c * lumped;
    for (int d : fixed) {
        expected.row(d).setZero();
        expected.col(d).setZero();
        expected(d, d) = 1.0;
    }
    EXPECT_LT(maxAbsDiff(fullMatrix(K).toDense(), expected) / expected.cwiseAbs().maxCoeff(), 1e-14);
    // Another pattern cannot be combined.
    SparseAssembler other(box.nodes(), tets);
    EXPECT_THROW(K.addScaled(1.0, other), std::invalid_argument);
}

TEST(SparseAssembler, CouplingBlocks) {
    BoxCase box;
    const auto& tets = box.mesh.tetrahedra;
    const int last = box.nodes() - 1;
    SparseAssembler A(box.nodes(), tets, {}, {NodePair{last, 0}});
    const auto blocks = randomSpdBlocks(tets.size(), 9);
    assembleBlocks(A, tets, blocks);
    Mat6 Kc = randomSpdBlocks(1, 10)[0].topLeftCorner<6, 6>();
    A.addCouplingMatrix(0, Kc);
    Eigen::MatrixXd expected = denseAssembly(box.nodes(), tets, blocks);
    const int dof[2] = {3 * last, 0};
    for (int p = 0; p < 2; ++p)
        for (int q = 0; q < 2; ++q) expected.block<3, 3>(dof[p], dof[q]) += Kc.block<3, 3>(3 * p, 3 * q);
    EXPECT_LT(maxAbsDiff(fullMatrix(A).toDense(), expected), 1e-12);
}

// NodeBlockCache against addNodeBlock, block by block into a dense copy: the same sequence over
// several passes with new values, a sequence that changes in the middle, another pattern, a fixed
// DOF, blocks below the diagonal (skipped) and on it (upper triangle).
TEST(SparseAssembler, NodeBlockCacheAddsAsAddNodeBlock) {
    BoxCase box;
    const auto& tets = box.mesh.tetrahedra;
    const int n = box.nodes();
    const int last = n - 1;
    SparseAssembler searched(n, tets, {4}, {NodePair{0, last}}), cached(searched);
    std::vector<std::pair<int, int>> sequence;
    for (const Tet& t : tets)
        for (int a = 0; a < 4; ++a)
            for (int b = 0; b < 4; ++b) sequence.emplace_back(t[a], t[b]);
    sequence.emplace_back(0, last);
    sequence.emplace_back(last, 0);
    NodeBlockCache cache;
    std::srand(12);
    for (int pass = 0; pass < 4; ++pass) {
        if (pass == 2) sequence[sequence.size() / 2] = {last, last};  // the sequence changes
        searched.setZero();
        cached.setZero();
        cache.restart();
        for (const auto& [u, v] : sequence) {
            const Mat3 B = Mat3::Random();
            searched.addNodeBlock(u, v, B, 0.5);
            cache.add(cached, u, v, B, 0.5);
        }
        EXPECT_EQ(maxAbsDiff(fullMatrix(searched).toDense(), fullMatrix(cached).toDense()), 0.0) << "pass " << pass;
    }
    // Another pattern: searched again.
    SparseAssembler other(n, tets, {}, {NodePair{0, last}});
    SparseAssembler otherSearched(other);
    cache.restart();
    for (const auto& [u, v] : sequence) {
        cache.add(other, u, v, Mat3::Identity());
        otherSearched.addNodeBlock(u, v, Mat3::Identity());
    }
    EXPECT_EQ(maxAbsDiff(fullMatrix(otherSearched).toDense(), fullMatrix(other).toDense()), 0.0);
    // A block outside the pattern (nodes 0 and last share no element) throws as addNodeBlock does.
    SparseAssembler plain(n, tets);
    cache.restart();
    EXPECT_THROW(cache.add(plain, 0, last, Mat3::Identity()), std::invalid_argument);
}

TEST(SparseAssembler, InvalidInputThrows) {
    BoxCase box;
    const auto& tets = box.mesh.tetrahedra;
    const int n = box.nodes();
    EXPECT_THROW(SparseAssembler(n, {Tet{0, 1, 2, n}}), std::invalid_argument);
    EXPECT_THROW(SparseAssembler(n, {Tet{0, 1, 1, 2}}), std::invalid_argument);
    EXPECT_THROW(SparseAssembler(n, tets, {3 * n}), std::invalid_argument);
    SparseAssembler A(n, tets);
    EXPECT_THROW(A.addElementMatrix(Tet{0, 1, 2, n - 1}, Mat12::Identity()), std::invalid_argument);  // not in pattern
    EXPECT_THROW(A.addElementMatrix(static_cast<int>(tets.size()), Mat12::Identity()), std::out_of_range);
    EXPECT_THROW(A.addDiagonal(Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

}  // namespace
}  // namespace soro::fem
