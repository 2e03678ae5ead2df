#pragma once
// Tetrahedral force-field interface of the numerics layer (no Simbody header here: built with NDEBUG).
//
// A force field sees the nodal positions of one soft body as a flat vector x of size 3n
// (node-major: x[3i+0..2] = position of node i, mm) and contributes
//   W(x)            strain energy (mN.mm = uJ),
//   f(x) = -dW/dx   the elastic force ON the nodes (mN), added into a 3n vector,
//   K(x) = d2W/dx2  the consistent tangent stiffness (mN/mm), added element by element.
// With these signs the quasi-static equilibrium of Eq. 1 of the seed paper reads
//   f_ext + f(x) + H^T lambda = 0 and Newton solves K dx = f_ext + f(x) (+ H^T lambda).
// The model (rest shape, material constants) is fixed at construction; positions come in as an
// argument, so a force field holds no state and can be shared by many runs.
#include <Eigen/Core>
#include <array>
#include <vector>

namespace soro::fem {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Mat12 = Eigen::Matrix<double, 12, 12>;
using Tet = std::array<int, 4>;

// Receives the 12x12 element stiffness blocks (rows/cols ordered node-major over `nodes`).
class ElementMatrixSink {
public:
    virtual ~ElementMatrixSink() = default;
    virtual void addElementMatrix(const Tet& nodes, const Mat12& Ke) = 0;
};

// df -= K_e v on the element's nodes (v and df: 3n vectors, K_e node-major over `nodes`).
inline void subtractElementProduct(const Tet& nodes, const Mat12& Ke, const Eigen::Ref<const Eigen::VectorXd>& v,
                                   Eigen::Ref<Eigen::VectorXd> df) {
    Eigen::Matrix<double, 12, 1> ve;
    for (int a = 0; a < 4; ++a) ve.segment<3>(3 * a) = v.segment<3>(3 * nodes[a]);
    const Eigen::Matrix<double, 12, 1> fe = Ke * ve;
    for (int a = 0; a < 4; ++a) df.segment<3>(3 * nodes[a]) -= fe.segment<3>(3 * a);
}

class ForceField {
public:
    virtual ~ForceField() = default;
    // true when addForce is -dW/dx of calcEnergy (the force has a potential), so that Newton's
    // line search may use the total potential; false for SOFA's corotational "large" force, which
    // is not the gradient of an energy (a line search then uses the residual norm).
    virtual bool hasPotential() const { return true; }
    // W(x), in mN.mm.
    virtual double calcEnergy(const Eigen::Ref<const Eigen::VectorXd>& x) const = 0;
    // f += -dW/dx, in mN.
    virtual void addForce(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> f) const = 0;
    // K += d2W/dx2 (symmetric), in mN/mm, one 12x12 block per element.
    virtual void addStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, ElementMatrixSink& K) const = 0;
    // f += -dW/dx and K += d2W/dx2 at the same x in one pass over the elements (an implicit step
    // needs both: fields share their per-element work, e.g. the corotational rotation). Default:
    // addForce then addStiffness.
    virtual void addForceAndStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> f,
                                      ElementMatrixSink& K) const {
        addForce(x, f);
        addStiffness(x, K);
    }
    // The tangent for the Newton iterations of quasi-static solves (StaticNewton), when it differs
    // from addStiffness: a model whose addStiffness leaves terms of the force's derivative out
    // (SOFA's corotational R K0 R^T has no derivative of R, the implicit step needs it that way)
    // gives a closer one here, so that Newton converges fast at large rotations. It may be
    // indefinite (Newton then uses addPositiveStiffness). Default: addStiffness.
    virtual void addNewtonStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, ElementMatrixSink& K) const {
        addStiffness(x, K);
    }
    // df += (df/dx)(x) v: the exact directional derivative of addForce (mN), whether or not the
    // force has a potential, for Newton on the exact Jacobian (fem/Continuation.h: GMRES on
    // SOFA's "large" force, whose Jacobian is not symmetric and not any tangent we factor).
    // Default: -K v with the blocks of addNewtonStiffness, exact where that is the force's
    // derivative (every field but SOFA's "large", which overrides this).
    virtual void addForceDerivative(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& v,
                                    Eigen::Ref<Eigen::VectorXd> df) const {
        struct Product : ElementMatrixSink {
            const Eigen::Ref<const Eigen::VectorXd>& v;
            Eigen::Ref<Eigen::VectorXd>& df;
            Product(const Eigen::Ref<const Eigen::VectorXd>& v_, Eigen::Ref<Eigen::VectorXd>& df_) : v(v_), df(df_) {}
            void addElementMatrix(const Tet& nodes, const Mat12& Ke) override { subtractElementProduct(nodes, Ke, v, df); }
        } product(v, df);
        addNewtonStiffness(x, product);
    }
    // A positive semi-definite approximation of K, for Newton iterations where the exact tangent
    // is indefinite (corotational elements under strong compression). Default: the exact K.
    virtual void addPositiveStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, ElementMatrixSink& K) const {
        addStiffness(x, K);
    }
};

}  // namespace soro::fem
