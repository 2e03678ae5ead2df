#pragma once
// An observer that corrects its FEM model from the measurements while it controls (the seed
// paper's future work; docs/control.md, "The adaptive observer"). Linked from a controller
// (`estimator="@adapt"`), it estimates at every control sample k, from the measured effector rows
// y_k and the observer's prediction delta_e(theta_k), the parameters
//   theta = (s_1 ... s_q,  f_1 ... f_e)
// s_i the stiffness scale of the force field i named in `stiffness` (E_i -> s_i E_i: an element
// group's Young's modulus), f_j a constant load (mN) on effector row j (what an unmodelled weight
// or a ball on the effector looks like), by recursive least squares (control/ParameterEstimator.h)
// on the sensitivity Phi = d delta_e / d theta from the FEM model: one extra solve per parameter
// with the sample's factor (ConstraintStep::calcSensitivity: the lengths of the cables the servos
// hold fixed). The observer's model takes the new estimate from the next sample on, so its state,
// W_ea, W_aa and J follow it. Every update goes into the controller's history (ControlSample::
// estimate) and the ControllerMonitor's columns.
//
// Known load: `gravity` adds the weight of the observer's masses to its model (from the run's first
// sample; the paper's observer has none: it does not know the weight).
// Identifiability: with cables held at their lengths (servos), the configuration depends on the
// loads divided by the stiffness only; a stiffness scale is determined only by a load the model
// knows (gravity on its known mass). The excitation test of the estimator leaves directions the
// data do not determine where they are.
//
//   <AdaptiveObserver name="adapt" stiffness="fem" forgetting="0.99"/>
#include "control/ParameterEstimator.h"
#include "core/Component.h"
#include "core/Sample.h"

#include <memory>

namespace soro {

class ConstraintSolver;
class ConstraintSolverTask;
struct ConstraintSpace;
class SoftForceField;
namespace fem {
class ForceField;
}

class AdaptiveObserver : public Component {
public:
    Link<ConstraintSolver> solver{this, "solver", "ConstraintSolver", "The observer's ConstraintSolver (default: the one of this node)"};
    Attr<Vec3> gravity{this, "gravity", Vec3(0, 0, 0), "mm/s^2",
                       "The robot's weight as the model knows it: gravity on the observer's masses, added to its model "
                       "from the run's first sample on (for an observer whose node has no gravity, as the paper's; 0: none). "
                       "With servo-held cables a stiffness scale is determined only through a load the model knows"};
    Attr<std::vector<std::string>> stiffness{this, "stiffness", {}, "",
                                             "Paths of the force fields (TetrahedronFEMForceField, ...) of the observer's body whose "
                                             "stiffness scale s is estimated (E -> s E), one parameter each, as links without the '@' "
                                             "(fem, ../Observer/fem, /Observer/Layer/fem; none: no stiffness parameter)"};
    Attr<std::vector<double>> stiffnessBounds{this, "stiffnessBounds", {0.5, 2.0}, "", "Lower and upper bound of each stiffness scale",
                                              Check().positive()};
    Attr<double> stiffnessUncertainty{this, "stiffnessUncertainty", 0.3, "", "Prior standard deviation of each stiffness scale (starting at 1)",
                                      Check().positive()};
    Attr<bool> effectorLoad{this, "effectorLoad", true, "",
                            "Estimate a constant load on each effector row (an unmodelled weight or ball on the effector), starting at 0"};
    Attr<double> loadBound{this, "loadBound", 2000.0, "mN", "Bound of each effector row's load: -loadBound ... loadBound", Check().positive()};
    Attr<double> loadUncertainty{this, "loadUncertainty", 500.0, "mN", "Prior standard deviation of each effector row's load", Check().positive()};
    Attr<double> measurementNoise{this, "measurementNoise", 0.1, "mm", "Standard deviation of the measurement noise per row (the sensor's)",
                                  Check().positive()};
    Attr<double> forgetting{this, "forgetting", 0.99, "",
                            "Forgetting factor lambda of the least squares (memory about 1 / (1 - lambda) control samples)",
                            Check().range(0.5, 1.0)};
    Attr<double> minExcitation{this, "minExcitation", 100.0, "",
                               "Excitation test: a direction of the parameters is updated only when the information of the "
                               "data of the window on it is at least this times the prior's",
                               Check().positive()};
    Attr<double> maxStep{this, "maxStep", 0.2, "",
                         "Largest change of a parameter per update, in its prior standard deviations (a trust region: the "
                         "model is linearized at the current estimate)",
                         Check().positive()};
    Attr<double> outlierGate{this, "outlierGate", 5.0, "",
                             "A measurement whose innovation is more than this many standard deviations (normalized, "
                             "Mahalanobis) from the prediction, and this many times the recent ones' RMS, is scaled down "
                             "to it (a bounded change)",
                             Check().positive()};

    void init(Scene& scene) override;
    void addToSystem(SystemBuilder& builder) override;
    const ConstraintSolver& getSolver() const { return *solver_; }
    // Parameter names for outputs: "stiffness_<field path>" ..., "load_<effector row>" ...
    const std::vector<std::string>& getParameterNames() const { return names_; }
    ParameterEstimatorSettings makeSettings() const;
    const std::vector<const fem::ForceField*>& getForceFields() const { return fields_; }

    class Run;
    // The estimator of one run.
    std::unique_ptr<Run> makeRun() const;

private:
    const ConstraintSolver* solver_ = nullptr;
    std::vector<const Component*> fieldComponents_;  // the stiffness links, resolved at init
    std::vector<const fem::ForceField*> fields_;
    std::vector<std::string> names_;
};

class AdaptiveObserver::Run {
public:
    explicit Run(const AdaptiveObserver& component) : component_(component), estimator_(component.makeSettings()) {}
    // At the run's first sample: the known weight (gravity) on the observer.
    void begin(ConstraintSolverTask& observer) const;
    // At control sample k: one update from the measured rows and the observer's space and task;
    // the new estimate is set on the observer for its next sample. Throws std::runtime_error
    // naming the component.
    ParameterUpdate update(const Eigen::VectorXd& measured, const ConstraintSpace& space, ConstraintSolverTask& observer);

private:
    const AdaptiveObserver& component_;
    ParameterEstimator estimator_;
};

}  // namespace soro
