#include "fem/TetMass.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace soro::fem {

std::vector<double> calcUniformVertexMass(int numNodes, double vertexMass) {
    if (numNodes < 0) throw std::invalid_argument("UniformMass: negative node count");
    if (!(vertexMass > 0) || !std::isfinite(vertexMass))
        throw std::invalid_argument("UniformMass: vertexMass must be > 0 kg, got " + std::to_string(vertexMass));
    return std::vector<double>(numNodes, vertexMass);
}

std::vector<double> calcUniformTotalMass(int numNodes, double totalMass) {
    if (numNodes <= 0) throw std::invalid_argument("UniformMass: totalMass needs at least one node");
    if (!(totalMass > 0) || !std::isfinite(totalMass))
        throw std::invalid_argument("UniformMass: totalMass must be > 0 kg, got " + std::to_string(totalMass));
    return std::vector<double>(numNodes, totalMass / numNodes);
}

MeshMatrixMass::MeshMatrixMass(TetElements elements, const ElementValues& massDensity, bool lumping)
    : elements_(std::move(elements)), density_(elements_.getNumElements()), lumping_(lumping) {
    massDensity.checkSize(density_.size(), "massDensity");
    for (std::size_t e = 0; e < density_.size(); ++e) {
        density_[e] = massDensity(e);
        if (!(density_[e] > 0) || !std::isfinite(density_[e]))
            throw std::invalid_argument("MeshMatrixMass: massDensity must be > 0 kg/mm^3, got " +
                                        std::to_string(density_[e]) +
                                        (massDensity.size() == 1 ? "" : " (element " + std::to_string(e) + ")"));
    }
}

double MeshMatrixMass::calcTotalMass() const {
    double m = 0;
    for (int e = 0; e < elements_.getNumElements(); ++e) m += density_[e] * elements_.getRest(e).volume;
    return m;
}

std::vector<double> MeshMatrixMass::calcLumpedMass() const {
    // m_a += rho V0 / 4 for the four nodes of each element
    std::vector<double> m(elements_.getNumNodes(), 0.0);
    for (int e = 0; e < elements_.getNumElements(); ++e) {
        const double quarter = density_[e] * elements_.getRest(e).volume / 4;
        for (int node : elements_.getTet(e)) m[node] += quarter;
    }
    return m;
}

void MeshMatrixMass::addMassMatrix(ElementMatrixSink& M) const {
    Mat12 Me;
    for (int e = 0; e < elements_.getNumElements(); ++e) {
        const double me = density_[e] * elements_.getRest(e).volume;
        if (lumping_) {
            // diagonal row sums: rho V0 / 4 per DOF
            Me = Mat12::Identity() * (me / 4);
        } else {
            // rho V0 / 20 (1 + d_ab) I3
            Me.setZero();
            for (int a = 0; a < 4; ++a)
                for (int b = 0; b < 4; ++b) Me.block<3, 3>(3 * a, 3 * b) = Mat3::Identity() * (me / 20 * (a == b ? 2 : 1));
        }
        M.addElementMatrix(elements_.getTet(e), Me);
    }
}

}  // namespace soro::fem
