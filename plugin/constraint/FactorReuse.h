#pragma once
// The dynamic sample of a ConstraintSolver whose body takes one linearized implicit step per
// sample (EulerImplicitSolver newtonIterations = substeps = 1): the step with the tensions held on
// a factor of A = M/h^2 + D/h + K that may be held over samples (fast mode), then W, the actuation
// and the correction with that same A (Eq. 9). With refactorEvery = 1 (exact mode) A is factored
// at x_k at every sample.
//
// When to refactor (refactorEvery = k > 1): after k samples on a factor, when a node moved more
// than refactorDisplacement since it was made, or (complianceTolerance t) when the largest change
// of an element's deformation gradient since then, max_e max_ij |F_e - F_e,held|, exceeds the
// allowed change: each factorization measures how far the held W_ea had drifted from the new one
// (relative, Frobenius, at that sample's rows), divides by the deformation change to get a drift
// rate r, and allows min(0.8 t / r, 2 x that change) until the next.
// How W uses the held factor (heldCompliance): the point compliance of fem/Compliance.h (one
// 3P-column solve per factorization, none per sample) or a solve of A^-1 H_a^T at every sample;
// auto: the points when 3P <= 4m. checkCompliance: the exact W_ea at every sample with a second
// stepper, compared (ConstraintSpace::complianceError).
#include "constraint/ConstraintStep.h"
#include "fem/Compliance.h"
#include "fem/TetElements.h"

#include <limits>
#include <memory>

namespace soro {

class FactorReuse {
public:
    // checkStepper: a second stepper for checkCompliance, or nullptr.
    FactorReuse(ConstraintStep& step, DynamicStepper& stepper, DynamicStepper* checkStepper);
    // The initial sample: the constraint space at rest; its factor, A(x_0), is held.
    void atInitialSample(const Eigen::VectorXd& x);
    // Sample k >= 1 from (x_k, v_k) with lambda_k and delta_a,k: advances (x, v), returns
    // lambda_{k+1}. checkMs: the wall time of checkCompliance (not counted in the timings).
    Eigen::VectorXd solveSample(Eigen::VectorXd& x, Eigen::VectorXd& v, const Eigen::VectorXd& lambdaPrev, const Eigen::VectorXd& deltaAPrev,
                                double& checkMs);
    // The held factor is stale (the inertia changed): refactor at the next sample.
    void dropFactor() { xRefactored_.resize(0); }

private:
    bool usesPointCompliance();
    double calcMotionSinceFactor(const Eigen::VectorXd& x) const;
    double calcDeformationChangeSinceFactor(const Eigen::VectorXd& x) const;
    void keepDeformationAtFactor(const Eigen::VectorXd& x);
    bool needsRefactor(const Eigen::VectorXd& x, double deformationChange) const;
    void adaptAllowedDeformationChange(double deformationChange);
    void setUpPointCompliance(Eigen::Index dofs);
    int pointSlot(const ConstraintPoints& points, int index);
    void calcPointRows(const Eigen::VectorXd& x, Eigen::MatrixXd& ha, Eigen::MatrixXd& he) const;
    Eigen::MatrixXd linearizeWithPointCompliance(const Eigen::VectorXd& x);
    double calcComplianceError(const Eigen::VectorXd& xStart, const Eigen::VectorXd& xFree);

    ConstraintStep& step_;
    const ConstraintSolver& component_;
    DynamicStepper& stepper_;
    DynamicStepper* checkStepper_;                   // checkCompliance: exact factors at every sample
    Eigen::VectorXd xRefactored_;                    // where the held factor was made
    int samplesOnFactor_ = 0;                        // steps taken with it
    std::unique_ptr<fem::TetElements> elements_;     // complianceTolerance: the body's elements,
    std::vector<fem::Mat3> deformationAtFactor_;     // their F where the held factor was made,
    double allowedChange_ = 0;                       // and the change of F allowed on it
    double factorJump_ = std::numeric_limits<double>::quiet_NaN();  // at a refresh: |W_ea,held - W_ea| / |W_ea|
    // The held factor's compliance on the P constraint points (fem/Compliance.h).
    struct HeldPoints {
        std::vector<std::pair<const ConstraintPoints*, int>> points;  // P distinct (point set, index)
        std::vector<std::vector<int>> cableSlots, effectorSlots;      // each one's points -> slots
        Eigen::MatrixXd Jt;                                           // J_P^T, 3n x 3P
        fem::PointCompliance compliance;                              // Z, C
        bool valid = false;
    } held_;
};

}  // namespace soro
