#include "fem/LinearTetrahedronFEM.h"

namespace soro::fem {

LinearTetrahedronFEM::LinearTetrahedronFEM(TetElements elements, std::vector<Lame> lame)
    : TetForceField(std::move(elements)), lame_(std::move(lame)) {
    if (static_cast<int>(lame_.size()) != getElements().getNumElements())
        throw std::invalid_argument("LinearTetrahedronFEM: expected one Lame pair per element");
}

LinearTetrahedronFEM::LinearTetrahedronFEM(const std::vector<Vec3>& rest, const std::vector<Tet>& tets,
                                           const ElementValues& E, const ElementValues& nu)
    : LinearTetrahedronFEM(TetElements(rest, tets), lameFromYoungPoisson(E, nu, tets.size())) {}

LinearTetrahedronFEM::LinearTetrahedronFEM(const Eigen::VectorXd& rest, const std::vector<Tet>& tets,
                                           const ElementValues& E, const ElementValues& nu)
    : LinearTetrahedronFEM(TetElements(rest, tets), lameFromYoungPoisson(E, nu, tets.size())) {}

// psi = Hooke energy of H = F - I
double LinearTetrahedronFEM::calcEnergyDensity(int e, const Mat3& F) const {
    return hookeEnergyDensity(F - Mat3::Identity(), lame_[e]);
}

// P = sigma(F - I)
Mat3 LinearTetrahedronFEM::calcFirstPiola(int e, const Mat3& F) const {
    return hookeStress<Mat3>(F - Mat3::Identity(), lame_[e]);
}

// dP/dF = C, independent of F
Mat9 LinearTetrahedronFEM::calcTangent(int e, const Mat3&) const { return hookeTangent(lame_[e]); }

double LinearTetrahedronFEM::calcElementVonMises(int e, const Mat3& F) const {
    return vonMises(calcFirstPiola(e, F));
}

}  // namespace soro::fem
