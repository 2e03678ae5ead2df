#pragma once
// The metrics of one design variant (docs/sweeps.md), computed on the variant's scene with its
// quasi-static ConstraintSolver (the observer: W_ea, W_aa at every sample; Eq. 4-12 of the seed
// paper):
//   rest (the first sample, the actuators at their initial commands): singular values of W_ea
//     (mm/mN) and of J = W_ea W_aa^+ (mm/mm), their condition numbers, rank(J), the
//     manipulability prod_i sigma_i(J);
//   workspace (<Workspace samples=N>): N cable displacements drawn uniformly in
//     [-maxNegativeDisp (0 when unlimited), maxPositiveDisp] of each actuator, the same N for every
//     variant (one generator seeded by the sweep's seed: common random numbers, so differences
//     between variants are the design's, not the draw's). The solver walks from one draw to the
//     next in samples that change no cable by more than `step` (<Workspace step>, at most the
//     actuators' maxDispVariation: large steps of several cables at once can make the quasi-static
//     Newton solve diverge), each from the previous equilibrium; the point is taken at the draw. From the effector positions: the convex hull's volume (mm^3; 0 when
//     the points span less than 3 dimensions), the extent along each row (max - min, mm), the
//     fraction of samples whose sigma_min(J) < nearSingular, and the effort: the largest cable
//     tension over the samples (mN);
//   accuracy (<Accuracy controller=... targets=K>): for each of K targets (points of the nominal
//     design's workspace, the same for every variant), from rest, the scene's controller drives
//     the effector to the target (ControllerTask::setGoal) for at most `samples` control
//     samples: the fraction of targets reached (error <= tolerance), the mean control samples
//     to reach them, the final error (mean and largest over the targets, mm) and the saturated
//     control samples (summed).
// A metric not computed (its element absent, or no target reached for samples_to_converge) is NaN.
#include "core/Scene.h"
#include "sweep/SweepFile.h"

#include <Eigen/Core>

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

namespace soro::sweep {

// Thrown when the stop flag was raised during an evaluation (nothing of it is recorded).
class Interrupted : public std::runtime_error {
public:
    Interrupted() : std::runtime_error("interrupted") {}
};

// The metric columns of a sweep, in result order.
std::vector<std::string> getMetricNames(const SweepFile& sweep);

// Checks that a scene built for the sweep has what its metrics need (the solver, finite
// displacement limits for the workspace, the controller); throws SceneError at the sweep element
// that asks for the missing piece.
void checkSceneForSweep(const Scene& scene, const SweepFile& sweep);

struct Evaluation {
    std::vector<double> metrics;                  // getMetricNames order
    std::vector<Eigen::VectorXd> workspacePoints; // effector rows at the workspace samples (mm)
    std::string note;                             // e.g. why the hull is degenerate
};

// Evaluates the design of `scene`. `targets` (effector rows, mm) are the accuracy targets (may be
// empty without <Accuracy>). Throws Interrupted when *stop becomes true, RuntimeError when a
// solve fails.
Evaluation evaluateDesign(Scene& scene, const SweepFile& sweep, const std::vector<Eigen::VectorXd>& targets,
                          const std::atomic<bool>* stop = nullptr);

// K targets for the accuracy metric: K distinct workspace points of the nominal design, chosen by
// a generator seeded by the sweep's seed.
std::vector<Eigen::VectorXd> chooseTargets(const SweepFile& sweep, const Evaluation& nominal);

}  // namespace soro::sweep
