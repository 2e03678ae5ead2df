#pragma once
// Common base of the tetrahedral force fields (numerics layer, no Simbody): a model is an energy
// density psi(F) of the per-element deformation gradient F; this class sums the elements.
//
//   W(x)  = sum_e V0_e psi_e(F_e)                        (mN.mm)
//   f(x)  = -dW/dx:      f_a -= V0 P g_a                  (mN), P = d psi / dF
//   K(x)  = d2W/dx2:     K_e = V0 B^T (dP/dF) B           (mN/mm), one 12x12 block per element
// (see TetElements.h for F, g_a, B). Models implement the per-element psi, P, dP/dF and the
// Cauchy stress; the loops, the scatter and the 9x9 -> 12x12 contraction live here only once
// (a model may replace the contraction by a direct form of K_e: calcElementStiffnessMatrix).
#include "fem/TetElements.h"

#include <stdexcept>
#include <string>

namespace soro::fem {

// K_e+ = V max(Lambda, 0) V^T, the projection of a symmetric element block onto the positive
// semi-definite ones (K_e = V Lambda V^T); K_e itself where no eigenvalue is negative beyond the
// round-off of the null translations (1e-12 of the largest). For the Newton tangents of models
// whose exact one is indefinite (hyperelastic, corotational under compression).
void projectOntoPositive(Mat12& Ke);

// Thrown by force fields whose energy is undefined for det F <= 0 (NeoHookean): addForce and
// addStiffness throw it on the first inverted element (the output may then hold the contributions
// of the elements before it); calcEnergy returns +infinity instead so that a line search backs off.
class InvertedElementError : public std::runtime_error {
public:
    InvertedElementError(int element, double J)
        : std::runtime_error("inverted tetrahedron " + std::to_string(element) + " (det F = " + std::to_string(J) +
                             ")"),
          element_(element), J_(J) {}
    int getElement() const { return element_; }
    double getJ() const { return J_; }

private:
    int element_;
    double J_;
};

class TetForceField : public ForceField {
public:
    explicit TetForceField(TetElements elements) : elements_(std::move(elements)) {}

    const TetElements& getElements() const { return elements_; }

    // ForceField; x is 3n (mm). Throw std::invalid_argument on a size mismatch.
    double calcEnergy(const Eigen::Ref<const Eigen::VectorXd>& x) const override;
    void addForce(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> f) const override;
    void addStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, ElementMatrixSink& K) const override;
    void addForceAndStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> f,
                              ElementMatrixSink& K) const override;

    // Von Mises equivalent of the element Cauchy stress (kPa), one value per element (see each
    // model for which stress; +infinity for an element where the model is undefined).
    std::vector<double> calcVonMisesStress(const Eigen::Ref<const Eigen::VectorXd>& x) const;

protected:
    // Per-element model: energy density psi (kPa), first Piola-Kirchhoff stress P = dpsi/dF (kPa),
    // its derivative dP/dF (9x9 on vec(F), kPa) and the von Mises stress (kPa) at F.
    virtual double calcEnergyDensity(int e, const Mat3& F) const = 0;
    virtual Mat3 calcFirstPiola(int e, const Mat3& F) const = 0;
    virtual Mat9 calcTangent(int e, const Mat3& F) const = 0;
    virtual double calcElementVonMises(int e, const Mat3& F) const = 0;
    // The 12x12 stiffness block K_e = V0 B^T (dP/dF) B of element e at F (what addStiffness hands
    // to the sink). The default contracts calcTangent(e, F) (TetElements::calcElementStiffness);
    // a model may override it with a cheaper direct form of the same matrix.
    virtual void calcElementStiffnessMatrix(int e, const Mat3& F, Mat12& Ke) const;
    // P and K_e of element e at F together (addForceAndStiffness). The default calls
    // calcFirstPiola and calcElementStiffnessMatrix; a model may share their work.
    virtual void calcElementForceAndStiffness(int e, const Mat3& F, Mat3& P, Mat12& Ke) const;

private:
    TetElements elements_;
};

}  // namespace soro::fem
