#include "fem/Material.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace soro::fem {

void ElementValues::checkSize(std::size_t numElements, const char* what) const {
    if (values_.size() != 1 && values_.size() != numElements)
        throw std::invalid_argument(std::string(what) + ": expected 1 value or one per element (" +
                                    std::to_string(numElements) + "), got " + std::to_string(values_.size()));
}

namespace {
std::string at(std::size_t e, const ElementValues& v) {
    return v.size() == 1 ? std::string() : " (element " + std::to_string(e) + ")";
}
}  // namespace

std::vector<Lame> lameFromYoungPoisson(const ElementValues& E, const ElementValues& nu, std::size_t numElements) {
    E.checkSize(numElements, "youngModulus");
    nu.checkSize(numElements, "poissonRatio");
    std::vector<Lame> out(numElements);
    for (std::size_t e = 0; e < numElements; ++e) {
        const double Ee = E(e), nue = nu(e);
        // Reject non-physical or unsupported constants (NaN fails both tests).
        if (!(Ee > 0) || !std::isfinite(Ee))
            throw std::invalid_argument("youngModulus must be > 0 kPa, got " + std::to_string(Ee) + at(e, E));
        if (!(nue >= 0 && nue < 0.5))
            throw std::invalid_argument("poissonRatio must be in [0, 0.5), got " + std::to_string(nue) + at(e, nu));
        out[e].mu = Ee / (2 * (1 + nue));
        out[e].lambda = Ee * nue / ((1 + nue) * (1 - 2 * nue));
    }
    return out;
}

std::vector<Lame> lameFromShearBulk(const ElementValues& mu, const ElementValues& K, std::size_t numElements) {
    mu.checkSize(numElements, "shearModulus");
    K.checkSize(numElements, "bulkModulus");
    std::vector<Lame> out(numElements);
    for (std::size_t e = 0; e < numElements; ++e) {
        const double mue = mu(e), Ke = K(e);
        if (!(mue > 0) || !std::isfinite(mue))
            throw std::invalid_argument("shearModulus must be > 0 kPa, got " + std::to_string(mue) + at(e, mu));
        // K >= 2 mu / 3 is nu >= 0; K finite is nu < 0.5.
        if (!(Ke >= 2 * mue / 3) || !std::isfinite(Ke))
            throw std::invalid_argument("bulkModulus must be finite and >= 2/3 shearModulus (poissonRatio >= 0), got " +
                                        std::to_string(Ke) + at(e, K));
        out[e].mu = mue;
        out[e].lambda = Ke - 2 * mue / 3;
    }
    return out;
}

double hookeEnergyDensity(const Eigen::Matrix3d& H, const Lame& m) {
    const Eigen::Matrix3d eps = 0.5 * (H + H.transpose());
    const double tr = eps.trace();
    return m.mu * eps.squaredNorm() + 0.5 * m.lambda * tr * tr;
}

Mat9 hookeTangent(const Lame& m) {
    // C(i+3J, k+3L) = lambda d_iJ d_kL + mu (d_ik d_JL + d_iL d_Jk)
    Mat9 C = Mat9::Zero();
    for (int J = 0; J < 3; ++J)
        for (int i = 0; i < 3; ++i) {
            C(i + 3 * J, i + 3 * J) += m.mu;
            C(i + 3 * J, J + 3 * i) += m.mu;
        }
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) C(4 * i, 4 * k) += m.lambda;
    return C;
}

double vonMises(const Eigen::Matrix3d& s) {
    const Eigen::Matrix3d t = 0.5 * (s + s.transpose());
    const double d01 = t(0, 0) - t(1, 1), d12 = t(1, 1) - t(2, 2), d20 = t(2, 2) - t(0, 0);
    return std::sqrt(0.5 * (d01 * d01 + d12 * d12 + d20 * d20) +
                     3 * (t(0, 1) * t(0, 1) + t(1, 2) * t(1, 2) + t(2, 0) * t(2, 0)));
}

}  // namespace soro::fem
