#pragma once
// Sparse assembly of the 3n x 3n stiffness (or system) matrix of one soft body (numerics layer).
//
// The pattern is computed ONCE from the node count, the tetrahedra and optional extra node pairs
// (coupling blocks: springs, attachments), and stored as the UPPER triangle in compressed sparse
// column form with sorted row indices (CHOLMOD stype = +1). For every element the slots of the
// upper part of its block are precomputed, so re-assembly is
//     setZero();  for each element e: values[slot[e][k]] += Ke(p_k, q_k)
// with no search and no allocation (elements met in another order are found by their nodes:
// one binary search over the elements, then the same slots).
//
// Fixed DOFs (Dirichlet, "projected out"): the row and column of a fixed DOF are kept in the
// 3n x 3n matrix but hold only the diagonal, and that diagonal is always 1:
//     A(i,i) = 1,  A(i,j) = A(j,i) = 0  for i fixed, j != i.
// Their off-diagonal entries are not even in the pattern. A system A dx = b then decouples and
// gives dx_i = b_i; CholmodSolver zeroes b_i so that dx = 0 on every fixed DOF. Vectors keep
// their full 3n size (no renumbering). The fixed set is part of the pattern: to change it, build
// a new assembler (and the solver re-analyzes).
//
// Combinations without re-analysis. Backward Euler with Rayleigh damping D = alpha M + beta K
// needs A = M/h^2 + D/h + K = a M + b K with a = 1/h^2 + alpha/h, b = 1 + beta/h:
//   lumped mass m (3n vector):   K.scale(b); K.addDiagonal(m, a);
//   consistent mass (assembler M built from the same pattern, i.e. a copy of K's assembler):
//                                K.scale(b); K.addScaled(a, M);
// Copies of an assembler share its (immutable) pattern; only the values are copied.
//
// Element blocks Ke are 12x12, rows/cols node-major over the element's nodes (ForceField.h), and
// symmetric: only the upper triangle Ke(p,q), p <= q, is read.
#include "fem/ForceField.h"

#include <Eigen/SparseCore>
#include <array>
#include <memory>

namespace soro::fem {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using NodePair = std::array<int, 2>;
using SparseUpperView = Eigen::Map<const Eigen::SparseMatrix<double, Eigen::ColMajor, int>>;

class SparseAssembler : public ElementMatrixSink {
public:
    // Pattern of the blocks of `tetrahedra` and of `couplings` (node pairs) over nodeCount nodes;
    // every DOF has its diagonal in the pattern, even on a node that no element touches.
    // `fixedDofs` are DOF indices (3*node + component), duplicates allowed.
    // Throws std::invalid_argument on a node or DOF index out of range or a repeated node in an
    // element. Values start at zero (with 1 on the fixed diagonals).
    SparseAssembler(int nodeCount, const std::vector<Tet>& tetrahedra, const std::vector<int>& fixedDofs = {},
                    const std::vector<NodePair>& couplings = {});

    int size() const;  // 3n
    int nonZeros() const;  // stored entries of the upper triangle
    const std::vector<int>& getFixedDofs() const;  // sorted, unique
    bool isFixed(int dof) const;

    // Values: zero, then 1 on the fixed diagonals. Also restarts the element cursor (below).
    void setZero();
    // ElementMatrixSink: adds Ke into the slots of the element with these nodes. A cursor follows
    // the construction order, so elements met in that order cost no search. An element that is not
    // the cursor's is looked up among the construction's elements by its nodes as written (one
    // binary search over the elements; the cursor then follows on from it): a second force field
    // over the same tetrahedra, or a field on a subset of them (a stiffer layer), in any element
    // order, uses the precomputed slots. Nodes that match no element as written (another node
    // order, or not an element) are still added correctly, with a binary search per entry (the
    // "searched path"). Throws std::invalid_argument if an entry is not in the pattern.
    void addElementMatrix(const Tet& nodes, const Mat12& Ke) override;
    // Adds Ke into the precomputed slots of element `element` (index into the constructor's list).
    void addElementMatrix(int element, const Mat12& Ke);
    // Adds the 6x6 block of coupling `coupling` (node-major over its two nodes, upper triangle read).
    void addCouplingMatrix(int coupling, const Mat6& Kc);
    // Adds s * B at the block (u, v) of nodes u and v, for a symmetric matrix given block by block
    // (each block and its transpose (v, u) both passed): blocks below the diagonal (u > v) are
    // skipped, as the upper part holds their transposes; on the diagonal (u == v) the upper
    // triangle of B is read. Entries on fixed DOFs are skipped. The block must be in the pattern
    // (the tetrahedra's or a coupling's): throws std::invalid_argument otherwise. Searched, for
    // sparse terms of few entries (a cavity's pressure stiffness).
    void addNodeBlock(int u, int v, const Mat3& B, double s = 1.0);
    // The slots addNodeBlock(u, v, ...) adds B(i, j) into, column-major (-1 where it skips the
    // entry), and the addition into such slots: a sequence of blocks repeated at every assembly
    // (NodeBlockCache) searches them once. Throws as addNodeBlock.
    using BlockSlots = std::array<int, 9>;
    BlockSlots findNodeBlockSlots(int u, int v) const;
    void addNodeBlockAt(const BlockSlots& slots, const Mat3& B, double s = 1.0);
    // A(i,i) += s * d(i) on every free DOF; d has size 3n (e.g. lumped mass, per DOF).
    void addDiagonal(const Eigen::Ref<const Eigen::VectorXd>& d, double s = 1.0);
    // A(i,i) += s on every free DOF.
    void addIdentity(double s);
    // A *= s on the free part (fixed diagonals stay 1).
    void scale(double s);
    // A += s * B; B must share this pattern (be a copy of this assembler or of its origin).
    // Throws std::invalid_argument otherwise.
    void addScaled(double s, const SparseAssembler& B);

    // Upper-triangle CSC view of the current values (valid while this assembler lives; the
    // pattern never changes). Full symmetric product: getUpperView().selfadjointView<Eigen::Upper>() * x.
    SparseUpperView getUpperView() const;
    // Opaque identity of the pattern: equal handles <=> same pattern (shared by copies).
    std::shared_ptr<const void> getPatternHandle() const;
    bool sharesPatternWith(const SparseAssembler& other) const;
    // Number of addElementMatrix(nodes, Ke) calls since setZero() that missed the cursor and were
    // found among the elements (precomputed slots), and that took the searched path (diagnostics
    // for the benchmark and tests).
    int getLookedUpElementCount() const { return lookedUpElements_; }
    int getSearchedElementCount() const { return searchedElements_; }

    struct Pattern;  // defined in SparseAssembler.cpp

private:
    void imposeFixedDiagonal();

    std::shared_ptr<const Pattern> pattern_;
    std::vector<double> values_;
    int cursor_ = 0;
    int lookedUpElements_ = 0;
    int searchedElements_ = 0;
};

// Node blocks added in the same sequence at every assembly (a cavity's pressure stiffness: the
// same (u, v) in the same order, only B changes): add(K, u, v, B) does K.addNodeBlock(u, v, B),
// with the slots searched at the first pass and reused from the next restart() on. A block that
// is not the one recorded at its place in the sequence (another (u, v), another pattern) is
// searched again and recorded, so a changed sequence stays correct. A per-run workspace.
class NodeBlockCache {
public:
    void restart() { next_ = 0; }
    void add(SparseAssembler& K, int u, int v, const Mat3& B, double s = 1.0);

private:
    struct Entry {
        int u, v;
        SparseAssembler::BlockSlots slots;
    };
    std::vector<Entry> entries_;
    size_t next_ = 0;
    std::shared_ptr<const void> pattern_;
};

}  // namespace soro::fem
