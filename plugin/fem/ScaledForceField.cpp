#include "fem/ScaledForceField.h"

namespace soro::fem {

namespace {

// Passes the element blocks on, times the scale; target() is the sink to hand to the field (the
// wrapped one itself at scale 1).
class ScaledSink final : public ElementMatrixSink {
public:
    ScaledSink(ElementMatrixSink& sink, double scale) : sink_(sink), scale_(scale) {}
    ElementMatrixSink& target() { return scale_ == 1 ? sink_ : *this; }
    void addElementMatrix(const Tet& nodes, const Mat12& Ke) override { sink_.addElementMatrix(nodes, scale_ * Ke); }

private:
    ElementMatrixSink& sink_;
    double scale_;
};

// f += s g, g the field's contribution alone (it adds into its argument). At s = 1 (every
// quasi-static run until an adaptive observer changes it) straight into f: no work added to
// the residual, and the sums of the field itself.
template <class Add>
void addScaled(double scale, Eigen::Ref<Eigen::VectorXd> f, Add add) {
    if (scale == 1) {
        add(f);
        return;
    }
    Eigen::VectorXd own = Eigen::VectorXd::Zero(f.size());
    add(own);
    f += scale * own;
}

}  // namespace

void ScaledForceField::addForce(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> f) const {
    addScaled(scale_, f, [&](Eigen::Ref<Eigen::VectorXd> own) { field_.addForce(x, own); });
}

void ScaledForceField::addStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, ElementMatrixSink& K) const {
    ScaledSink sink(K, scale_);
    field_.addStiffness(x, sink.target());
}

void ScaledForceField::addForceAndStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> f,
                                            ElementMatrixSink& K) const {
    ScaledSink sink(K, scale_);
    addScaled(scale_, f, [&](Eigen::Ref<Eigen::VectorXd> own) { field_.addForceAndStiffness(x, own, sink.target()); });
}

void ScaledForceField::addNewtonStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, ElementMatrixSink& K) const {
    ScaledSink sink(K, scale_);
    field_.addNewtonStiffness(x, sink.target());
}

void ScaledForceField::addForceDerivative(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& v,
                                          Eigen::Ref<Eigen::VectorXd> df) const {
    addScaled(scale_, df, [&](Eigen::Ref<Eigen::VectorXd> own) { field_.addForceDerivative(x, v, own); });
}

void ScaledForceField::addPositiveStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, ElementMatrixSink& K) const {
    ScaledSink sink(K, scale_);
    field_.addPositiveStiffness(x, sink.target());
}

}  // namespace soro::fem
