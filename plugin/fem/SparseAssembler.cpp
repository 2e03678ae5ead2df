#include "fem/SparseAssembler.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace soro::fem {

// The immutable part shared by copies: CSC upper pattern, diagonal slots, fixed DOFs and the
// precomputed slots of every element and coupling block.
struct SparseAssembler::Pattern {
    int dofs = 0;
    std::vector<int> colPtr;  // size dofs + 1
    std::vector<int> rowIdx;  // sorted within each column, rows <= column
    std::vector<int> diagSlot;  // per DOF
    std::vector<char> fixedMask;  // per DOF
    std::vector<int> fixedDofs;  // sorted, unique
    std::vector<Tet> tets;
    std::vector<int> tetSlots;  // kTetSlots per tetrahedron
    std::vector<std::pair<Tet, int>> tetOrder;  // (nodes as written, index), sorted: finds an element by its nodes
    std::vector<NodePair> couplings;
    std::vector<int> couplingSlots;  // kCouplingSlots per coupling

    // Slot of entry (row, col), row <= col, or -1 if it is not stored.
    int findSlot(int row, int col) const {
        const auto first = rowIdx.begin() + colPtr[col], last = rowIdx.begin() + colPtr[col + 1];
        const auto it = std::lower_bound(first, last, row);
        return (it != last && *it == row) ? static_cast<int>(it - rowIdx.begin()) : -1;
    }
    // Index of the element with exactly these nodes in this order (the first if repeated), or -1.
    int findElement(const Tet& nodes) const {
        const auto it = std::lower_bound(tetOrder.begin(), tetOrder.end(), std::make_pair(nodes, -1));
        return (it != tetOrder.end() && it->first == nodes) ? it->second : -1;
    }
};

namespace {

using Pattern = SparseAssembler::Pattern;

// Entries of the upper triangle (diagonal included) of the 3N x 3N block of an N-node element.
template <int N>
constexpr int kUpperCount = 3 * N * (3 * N + 1) / 2;
constexpr int kTetSlots = kUpperCount<4>;  // 78
constexpr int kCouplingSlots = kUpperCount<2>;  // 21

template <std::size_t N>
void checkNodes(const std::array<int, N>& nodes, int nodeCount) {
    for (std::size_t a = 0; a < N; ++a) {
        if (nodes[a] < 0 || nodes[a] >= nodeCount)
            throw std::invalid_argument("SparseAssembler: node " + std::to_string(nodes[a]) + " out of range [0, " +
                                        std::to_string(nodeCount) + ")");
        for (std::size_t b = 0; b < a; ++b)
            if (nodes[a] == nodes[b])
                throw std::invalid_argument("SparseAssembler: node " + std::to_string(nodes[a]) +
                                            " repeated in one element");
    }
}

// Slots of the block of `nodes`, in the order q = 0..3N-1, p = 0..q (column-major upper triangle
// of the element matrix). Local (p,q) maps to global (r,c), swapped into the upper triangle when
// r > c (the block is symmetric). Entries touching a fixed DOF get slot -1 (never written).
// Throws std::invalid_argument if a free entry is not in the pattern.
template <int N>
void computeSlots(const Pattern& P, const std::array<int, N>& nodes, int* slots) {
    checkNodes<N>(nodes, P.dofs / 3);
    int k = 0;
    for (int q = 0; q < 3 * N; ++q)
        for (int p = 0; p <= q; ++p) {
            int r = 3 * nodes[p / 3] + p % 3, c = 3 * nodes[q / 3] + q % 3;
            if (r > c) std::swap(r, c);
            if (P.fixedMask[r] || P.fixedMask[c]) {
                slots[k++] = -1;
                continue;
            }
            const int s = P.findSlot(r, c);
            if (s < 0)
                throw std::invalid_argument("SparseAssembler: entry (" + std::to_string(r) + ", " + std::to_string(c) +
                                            ") is not in the pattern");
            slots[k++] = s;
        }
}

// values[slots[k]] += Kb(p_k, q_k), in the order of computeSlots.
template <int N, class Block>
void scatter(const int* slots, const Block& Kb, double* values) {
    int k = 0;
    for (int q = 0; q < 3 * N; ++q)
        for (int p = 0; p <= q; ++p) {
            const int s = slots[k++];
            if (s >= 0) values[s] += Kb(p, q);
        }
}

std::shared_ptr<Pattern> buildPattern(int nodeCount, const std::vector<Tet>& tets, const std::vector<int>& fixedDofs,
                                      const std::vector<NodePair>& couplings) {
    if (nodeCount < 0) throw std::invalid_argument("SparseAssembler: negative node count");
    auto P = std::make_shared<Pattern>();
    P->dofs = 3 * nodeCount;
    P->tets = tets;
    P->couplings = couplings;

    // Fixed DOFs: mask and sorted unique list.
    P->fixedMask.assign(P->dofs, 0);
    for (int d : fixedDofs) {
        if (d < 0 || d >= P->dofs)
            throw std::invalid_argument("SparseAssembler: fixed DOF " + std::to_string(d) + " out of range [0, " +
                                        std::to_string(P->dofs) + ")");
        P->fixedMask[d] = 1;
    }
    for (int d = 0; d < P->dofs; ++d)
        if (P->fixedMask[d]) P->fixedDofs.push_back(d);

    // Node adjacency, upper: upperNeighbors[j] = nodes i <= j sharing an element with j (and j).
    std::vector<std::vector<int>> upperNeighbors(nodeCount);
    for (int j = 0; j < nodeCount; ++j) upperNeighbors[j].push_back(j);
    auto connect = [&](const auto& nodes) {
        checkNodes(nodes, nodeCount);
        for (int a : nodes)
            for (int b : nodes)
                if (a < b) upperNeighbors[b].push_back(a);
    };
    for (const Tet& t : tets) connect(t);
    for (const NodePair& c : couplings) connect(c);
    for (auto& list : upperNeighbors) {
        std::sort(list.begin(), list.end());
        list.erase(std::unique(list.begin(), list.end()), list.end());
    }

    // CSC upper pattern: column 3j+b holds rows 3i+a of the neighbours i < j, then 3j+0..b.
    // A fixed DOF keeps only its diagonal.
    P->colPtr.assign(P->dofs + 1, 0);
    P->diagSlot.resize(P->dofs);
    for (int j = 0; j < nodeCount; ++j)
        for (int b = 0; b < 3; ++b) {
            const int c = 3 * j + b;
            for (int i : upperNeighbors[j])
                for (int a = 0; a < 3; ++a) {
                    const int r = 3 * i + a;
                    if (r > c) break;
                    if (r == c) P->diagSlot[c] = static_cast<int>(P->rowIdx.size());
                    if (r == c || (!P->fixedMask[r] && !P->fixedMask[c])) P->rowIdx.push_back(r);
                }
            P->colPtr[c + 1] = static_cast<int>(P->rowIdx.size());
        }

    // Precomputed slots of every element and coupling block, and the elements sorted by nodes.
    P->tetOrder.resize(tets.size());
    for (std::size_t e = 0; e < tets.size(); ++e) P->tetOrder[e] = {tets[e], static_cast<int>(e)};
    std::sort(P->tetOrder.begin(), P->tetOrder.end());
    P->tetSlots.resize(tets.size() * kTetSlots);
    for (std::size_t e = 0; e < tets.size(); ++e) computeSlots<4>(*P, tets[e], &P->tetSlots[e * kTetSlots]);
    P->couplingSlots.resize(couplings.size() * kCouplingSlots);
    for (std::size_t e = 0; e < couplings.size(); ++e)
        computeSlots<2>(*P, couplings[e], &P->couplingSlots[e * kCouplingSlots]);
    return P;
}

}  // namespace

SparseAssembler::SparseAssembler(int nodeCount, const std::vector<Tet>& tetrahedra, const std::vector<int>& fixedDofs,
                                 const std::vector<NodePair>& couplings)
    : pattern_(buildPattern(nodeCount, tetrahedra, fixedDofs, couplings)) {
    values_.assign(pattern_->rowIdx.size(), 0.0);
    imposeFixedDiagonal();
}

int SparseAssembler::size() const { return pattern_->dofs; }
int SparseAssembler::nonZeros() const { return static_cast<int>(pattern_->rowIdx.size()); }
const std::vector<int>& SparseAssembler::getFixedDofs() const { return pattern_->fixedDofs; }
bool SparseAssembler::isFixed(int dof) const { return pattern_->fixedMask.at(dof) != 0; }

void SparseAssembler::imposeFixedDiagonal() {
    for (int d : pattern_->fixedDofs) values_[pattern_->diagSlot[d]] = 1.0;
}

void SparseAssembler::setZero() {
    std::fill(values_.begin(), values_.end(), 0.0);
    imposeFixedDiagonal();
    cursor_ = 0;
    lookedUpElements_ = 0;
    searchedElements_ = 0;
}

void SparseAssembler::addElementMatrix(const Tet& nodes, const Mat12& Ke) {
    const auto& tets = pattern_->tets;
    const int count = static_cast<int>(tets.size());
    // Follow the construction order; elsewhere, find the element by its nodes and follow on from it.
    if (cursor_ >= count || tets[cursor_] != nodes) {
        const int element = pattern_->findElement(nodes);
        if (element < 0) {
            // Not an element as written: find the slots by binary search (same mapping as the precomputed ones).
            int slots[kTetSlots];
            computeSlots<4>(*pattern_, nodes, slots);
            scatter<4>(slots, Ke, values_.data());
            ++searchedElements_;
            return;
        }
        cursor_ = element;
        ++lookedUpElements_;
    }
    scatter<4>(&pattern_->tetSlots[static_cast<std::size_t>(cursor_++) * kTetSlots], Ke, values_.data());
}

void SparseAssembler::addElementMatrix(int element, const Mat12& Ke) {
    if (element < 0 || element >= static_cast<int>(pattern_->tets.size()))
        throw std::out_of_range("SparseAssembler: element " + std::to_string(element) + " out of range");
    scatter<4>(&pattern_->tetSlots[static_cast<std::size_t>(element) * kTetSlots], Ke, values_.data());
}

void SparseAssembler::addCouplingMatrix(int coupling, const Mat6& Kc) {
    if (coupling < 0 || coupling >= static_cast<int>(pattern_->couplings.size()))
        throw std::out_of_range("SparseAssembler: coupling " + std::to_string(coupling) + " out of range");
    scatter<2>(&pattern_->couplingSlots[static_cast<std::size_t>(coupling) * kCouplingSlots], Kc, values_.data());
}

SparseAssembler::BlockSlots SparseAssembler::findNodeBlockSlots(int u, int v) const {
    BlockSlots slots;
    slots.fill(-1);
    if (u > v) return slots;
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < (u == v ? j + 1 : 3); ++i) {
            const int r = 3 * u + i, c = 3 * v + j;
            if (pattern_->fixedMask[r] || pattern_->fixedMask[c]) continue;
            const int slot = pattern_->findSlot(r, c);
            if (slot < 0)
                throw std::invalid_argument("SparseAssembler: entry (" + std::to_string(r) + ", " + std::to_string(c) + ") is not in the pattern");
            slots[3 * j + i] = slot;
        }
    return slots;
}

void SparseAssembler::addNodeBlockAt(const BlockSlots& slots, const Mat3& B, double s) {
    for (int k = 0; k < 9; ++k)
        if (slots[k] >= 0) values_[slots[k]] += s * B(k % 3, k / 3);
}

void SparseAssembler::addNodeBlock(int u, int v, const Mat3& B, double s) {
    if (u > v) return;
    addNodeBlockAt(findNodeBlockSlots(u, v), B, s);
}

void NodeBlockCache::add(SparseAssembler& K, int u, int v, const Mat3& B, double s) {
    if (next_ == 0 && pattern_ != K.getPatternHandle()) {
        entries_.clear();
        pattern_ = K.getPatternHandle();
    }
    if (next_ < entries_.size() && (entries_[next_].u != u || entries_[next_].v != v)) entries_.resize(next_);  // the sequence changed here
    if (next_ == entries_.size()) entries_.push_back({u, v, K.findNodeBlockSlots(u, v)});
    K.addNodeBlockAt(entries_[next_++].slots, B, s);
}

void SparseAssembler::addDiagonal(const Eigen::Ref<const Eigen::VectorXd>& d, double s) {
    if (d.size() != size())
        throw std::invalid_argument("SparseAssembler::addDiagonal: size " + std::to_string(d.size()) + ", expected " +
                                    std::to_string(size()));
    for (int i = 0; i < size(); ++i) values_[pattern_->diagSlot[i]] += s * d[i];
    imposeFixedDiagonal();
}

void SparseAssembler::addIdentity(double s) {
    for (int i = 0; i < size(); ++i) values_[pattern_->diagSlot[i]] += s;
    imposeFixedDiagonal();
}

void SparseAssembler::scale(double s) {
    Eigen::Map<Eigen::VectorXd>(values_.data(), values_.size()) *= s;
    imposeFixedDiagonal();
}

void SparseAssembler::addScaled(double s, const SparseAssembler& B) {
    if (!sharesPatternWith(B)) throw std::invalid_argument("SparseAssembler::addScaled: the matrices have different patterns");
    Eigen::Map<Eigen::VectorXd>(values_.data(), values_.size()) +=
        s * Eigen::Map<const Eigen::VectorXd>(B.values_.data(), B.values_.size());
    imposeFixedDiagonal();
}

SparseUpperView SparseAssembler::getUpperView() const {
    return SparseUpperView(size(), size(), nonZeros(), pattern_->colPtr.data(), pattern_->rowIdx.data(), values_.data());
}

std::shared_ptr<const void> SparseAssembler::getPatternHandle() const { return pattern_; }

bool SparseAssembler::sharesPatternWith(const SparseAssembler& other) const { return pattern_ == other.pattern_; }

}  // namespace soro::fem
