#pragma once
// A force field whose stiffness is scaled at run time (numerics layer): energy, force and every
// tangent of the wrapped field times s. For linear-elastic and hyperelastic tetrahedra whose
// constants all scale with Young's modulus at a fixed Poisson ratio (the corotational lambda, mu;
// NeoHookean C10, D1^-1), W(x; s E) = s W(x; E), so the wrapper is the field with E -> s E. The
// wrapped field is not owned and stays shared; the scale belongs to the wrapper (one per run:
// control/AdaptiveObserver.h estimates s while the robot moves).
#include "fem/ForceField.h"

namespace soro::fem {

class ScaledForceField final : public ForceField {
public:
    explicit ScaledForceField(const ForceField& field, double scale = 1.0) : field_(field), scale_(scale) {}
    const ForceField& getField() const { return field_; }
    double getScale() const { return scale_; }
    void setScale(double scale) { scale_ = scale; }

    bool hasPotential() const override { return field_.hasPotential(); }
    double calcEnergy(const Eigen::Ref<const Eigen::VectorXd>& x) const override { return scale_ * field_.calcEnergy(x); }
    void addForce(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> f) const override;
    void addStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, ElementMatrixSink& K) const override;
    void addForceAndStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> f, ElementMatrixSink& K) const override;
    void addNewtonStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, ElementMatrixSink& K) const override;
    void addForceDerivative(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& v,
                            Eigen::Ref<Eigen::VectorXd> df) const override;
    void addPositiveStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, ElementMatrixSink& K) const override;

private:
    const ForceField& field_;
    double scale_;
};

}  // namespace soro::fem
