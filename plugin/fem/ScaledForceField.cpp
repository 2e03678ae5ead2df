#include "fem/ScaledForceField.h"

namespace soro::fem {

namespace {

// Passes the element blocks on, times the scale.
class ScaledSink final : public ElementMatrixSink {
public:
    ScaledSink(ElementMatrixSink& sink, double scale) : sink_(sink), scale_(scale) {}
    void addElementMatrix(const Tet& nodes, const Mat12& Ke) override { sink_.addElementMatrix(nodes, scale_ * Ke); }

private:
    ElementMatrixSink& sink_;
    double scale_;
};

// f += s g, g the field's contribution alone (it adds into its argument).
template <class Add>
void addScaled(double scale, Eigen::Ref<Eigen::VectorXd> f, Add add) {
    Eigen::VectorXd own = Eigen::VectorXd::Zero(f.size());
    add(own);
    f += scale * own;
}

}  // namespace

void ScaledForceField::addForce(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> f) const {
    addScaled(scale_, f, [&](Eigen::VectorXd& own) { field_.addForce(x, own); });
}

void ScaledForceField::addStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, ElementMatrixSink& K) const {
    ScaledSink sink(K, scale_);
    field_.addStiffness(x, sink);
}

void ScaledForceField::addForceAndStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> f,
                                            ElementMatrixSink& K) const {
    ScaledSink sink(K, scale_);
    addScaled(scale_, f, [&](Eigen::VectorXd& own) { field_.addForceAndStiffness(x, own, sink); });
}

void ScaledForceField::addNewtonStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, ElementMatrixSink& K) const {
    ScaledSink sink(K, scale_);
    field_.addNewtonStiffness(x, sink);
}

void ScaledForceField::addForceDerivative(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& v,
                                          Eigen::Ref<Eigen::VectorXd> df) const {
    addScaled(scale_, df, [&](Eigen::VectorXd& own) { field_.addForceDerivative(x, v, own); });
}

void ScaledForceField::addPositiveStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, ElementMatrixSink& K) const {
    ScaledSink sink(K, scale_);
    field_.addPositiveStiffness(x, sink);
}

}  // namespace soro::fem
