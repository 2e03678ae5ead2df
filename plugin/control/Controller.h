#pragma once
// Controllers as components (Sec. III of the seed paper). A controller is called once per control
// sample k, in Phase::Control, after the ConstraintSolver (the observer) has computed sample k; it
// writes the actuator commands that the solver applies at the next control sample. See
// docs/control.md.
//
// Control samples: from `startTime` on, every `period` (the sampling period T, an integer multiple
// n of the scene's dt; default: every sample). The observer (quasi-static) solves at the control
// samples only (ConstraintSolverTask::setHold on the samples between), while a plant in another
// node runs every dt: n steps of its own per control sample. Before startTime the controller does
// nothing: the actuators hold their initial commands (initialForce) while the robot settles.
//
// The split follows the model / state rule: the Controller component holds the attributes (fixed
// once the scene is built); the per-run ControlLaw it makes (makeLaw) holds whatever the law
// changes during a run (an integrator, a filter). The generic ControllerTask does the rest:
//   1. measurement y_k from the run's MeasurementSource: the linked `sensor` (an EffectorSensor,
//      e.g. MotionCaptureSensor on a ServoCablePlant), or by default ObserverAsPlant (the
//      observer's own delta_e, the "ideal plant"); see control/RobotInterface.h;
//   2. goal rows y_d(t_k) from the linked Goal, or the PositionEffectors' effectorGoal;
//   3. the law's commands (Force: lambda target, mN; Displacement: delta_a target, mm);
//   4. saturation: Force targets clamped to [minForce, maxForce], Displacement targets to
//      [-maxNegativeDisp, maxPositiveDisp] and to delta_a,k +- maxDispVariation; a sample is
//      saturated when a command was clamped, the solver held an actuator at a limit at sample k,
//      or the law reports that the limits kept it from its commands (wereCommandsLimited).
//      Laws that build their targets from the current lambda_k / delta_a,k (as the observer laws
//      do) cannot wind up: the targets never accumulate beyond the limits;
//   5. setCommand() on the ConstraintSolverTask; with a `plant` (an ActuatorDriver) the same
//      commands are sent to it as a RobotCommand, force commands converted to displacement
//      targets delta_a,k + W_aa (lambda_cmd - lambda_k) (Eq. 8, the observer's W_aa) for drivers
//      that take displacements only; statistics; a one-line summary when the run ends.
#include "constraint/ConstraintSolver.h"
#include "constraint/ConstraintSpace.h"
#include "control/AdaptiveObserver.h"
#include "control/Goal.h"
#include "control/RobotInterface.h"
#include "core/Component.h"
#include "core/Sample.h"
#include "fem/PseudoInverse.h"

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace soro {

// The minimum-norm pseudo-inverse A^+ (singular values <= rankTolerance x the largest dropped; for a
// full-row-rank e x m A, m >= e, A^T (A A^T)^-1, Sec. II.B): fem/PseudoInverse.h, shared with the
// Jacobian analysis.
using fem::calcPseudoInverse;

// The limits of actuator i, from its attributes (infinite when not given): minForce,
// maxForce (mN), minDisplacement = -maxNegativeDisp, maxDisplacement = maxPositiveDisp (mm),
// maxDisplacementVariation (mm per sample); fem/Actuation.h, shared with the actuation QP.
using ActuatorLimits = fem::ActuatorLimits;

// What a law sees at sample k. Sizes: m actuators, e effector rows.
struct ControlContext {
    long sample = 0;                                // k
    double time = 0;                                // t_k, s
    double dt = 0;                                  // sampling period T, s
    const EffectorMeasurement& measured;            // y_k (e), from the plant
    const Eigen::VectorXd& goal;                    // y_d(t_k) (e), mm
    const ConstraintSpace& observer;                // the model at k: W_ea (e x m), W_aa (m x m), delta_e, delta_a, lambda
    const std::vector<ActuatorLimits>& limits;      // m

    const Eigen::MatrixXd& Wea() const { return observer.Wea; }        // mm/mN
    const Eigen::MatrixXd& Waa() const { return observer.Waa; }        // mm/mN
    const Eigen::VectorXd& deltaE() const { return observer.deltaE; }  // model effector rows, mm
    const Eigen::VectorXd& deltaA() const { return observer.deltaA; }  // cable shortenings, mm
    const Eigen::VectorXd& lambda() const { return observer.lambda; }  // cable tensions, mN
    int actuatorCount() const { return static_cast<int>(observer.lambda.size()); }
};

// The per-run part of a controller: called at every sample with the context; writes one command
// per actuator into `commands` (m entries, preset to HoldForce: keep the current tension).
class ControlLaw {
public:
    virtual ~ControlLaw() = default;
    virtual void calcCommands(const ControlContext& context, std::vector<ActuatorCommand>& commands) = 0;
    // Whether the last commands are not what the law wanted because of the actuators' limits,
    // although within them (a law that distributes its effort inside the limits): the sample is
    // then reported saturated, as when ControllerTask clamps a command.
    virtual bool wereCommandsLimited() const { return false; }
};

// The base of every controller component. Derived classes declare their attributes and makeLaw().
class Controller : public Component {
public:
    Link<ConstraintSolver> solver{this, "solver", "ConstraintSolver", "The ConstraintSolver (observer) driven (default: the one of this node)"};
    Link<Goal> goal{this, "goal", "Goal",
                    "Goal of the effector points: an EffectorGoal, CircleTrajectory or WaypointTrajectory (default: the "
                    "PositionEffectors' effectorGoal)"};
    Link<EffectorSensor> sensor{this, "sensor", "EffectorSensor",
                                "Where the measurement y_k comes from: a MotionCaptureSensor (or a real sensor's driver) (default: the "
                                "ideal plant, the observer's own delta_e)"};
    Link<ActuatorDriver> plant{this, "plant", "ActuatorDriver",
                               "Where the commands go besides the observer: a ServoCablePlant (or a real robot's driver), one "
                               "command per cable (default: none, the observer is the plant)"};
    Link<AdaptiveObserver> estimator{this, "estimator", "AdaptiveObserver",
                                     "An AdaptiveObserver that corrects the observer's model from the measurements at every control "
                                     "sample (default: none, the model is fixed). With a servo-driven plant, the observer's cables "
                                     "then take the plant's displacement targets (Eq. 8) in force mode too, so that the model is "
                                     "driven as the robot is"};

    Attr<double> period{this, "period", 0.0, "s",
                        "Sampling period T of the controller and its (quasi-static) observer: an integer multiple of the "
                        "scene's dt (0: every sample)",
                        Check().nonNegative()};
    Attr<double> startTime{this, "startTime", 0.0, "s",
                           "Time of the first control sample; before it the actuators hold their initial commands "
                           "(initialForce), e.g. while the robot settles",
                           Check().nonNegative()};

    void init(Scene& scene) override;
    void addToSystem(SystemBuilder& builder) override;
    std::unique_ptr<SampleTask> makeSampleTask(const RunContext& context) const override;

    // Samples per control sample (n = period / dt) and the index of the first control sample.
    long getSampleStride() const { return stride_; }
    long getFirstSample() const { return firstSample_; }
    bool isControlSample(long k) const { return k >= firstSample_ && (k - firstSample_) % stride_ == 0; }
    // Samples before the first control sample whose measurements an origin="start" goal averages (0 otherwise).
    long getStartWindowSamples() const { return startWindowSamples_; }
    double getSamplingPeriod() const { return static_cast<double>(stride_) * getNode()->getDt(); }

    // The law of one run.
    virtual std::unique_ptr<ControlLaw> makeLaw() const = 0;
    // The measurement of one run (the sensor's, default: ObserverAsPlant).
    virtual std::unique_ptr<MeasurementSource> makeMeasurementSource(const RunContext& context) const;

    const ConstraintSolver& getSolver() const { return *solver_; }
    // y_d(t) as effector rows (the goal's points through each PositionEffector's used directions),
    // or the solver's effectorGoal rows without a goal link. `startRows` is y_0, the measurement at
    // the first control sample, added to a goal with origin="start".
    Eigen::VectorXd calcGoalRows(double time, const ConstraintSpace& space, const Eigen::VectorXd& startRows) const;
    const std::vector<ActuatorLimits>& getLimits() const { return limits_; }

private:
    const ConstraintSolver* solver_ = nullptr;
    std::vector<ActuatorLimits> limits_;
    long stride_ = 1, firstSample_ = 0, startWindowSamples_ = 0;
    bool goalRelativeToStart_ = false;  // the goal's origin="start"
};

// One sample of a controller's run.
struct ControlSample {
    long sample = -1;
    double time = 0;                       // s
    Eigen::VectorXd measured, goal;        // y_k, y_d (e rows, mm)
    double errorNorm = 0;                  // |y_k - y_d|, mm
    std::vector<ActuatorCommand> commands; // sent for sample k+1 (after clamping)
    std::vector<ActuatorCommand> plantCommands;  // sent to the plant (empty without one): displacement targets for servo drivers
    std::vector<bool> clamped;             // per actuator: the law's command was clamped to a limit
    bool saturated = false;                // a command clamped, or the solver held an actuator at a limit at k
    double lawMicroseconds = 0;            // wall time of the law's calcCommands (soro bench control)
    std::optional<ParameterUpdate> estimate;  // with an estimator: its update at this sample (the model of the next one)
};

struct ControlStatistics {
    long samples = 0;
    long saturatedSamples = 0;
    double firstError = 0, lastError = 0, maxError = 0, sumError = 0;  // mm
};

class ControllerTask final : public SampleTask {
public:
    ControllerTask(const Controller& component, const RunContext& context);
    Phase getPhase() const override { return Phase::Control; }
    void atSample(const SampleInfo& sample, SimTK::State& state) override;
    void finish(const SampleInfo& lastSample, const SimTK::State& state) override;

    const ControlSample& getLast() const { return history_.back(); }
    const std::vector<ControlSample>& getHistory() const { return history_; }
    const ControlStatistics& getStatistics() const { return statistics_; }
    const MeasurementSource& getMeasurementSource() const { return *measurement_; }

    // Run-time changes by a program driving the run (a design sweep, an interactive tool):
    // the goal rows y_d for the next control samples instead of the goal link (std::nullopt: the
    // link again), and a pause, during which the controller sends no commands (others may drive
    // the actuators through the ConstraintSolverTask) and the observer solves at every sample.
    void setGoal(std::optional<Eigen::VectorXd> rows) { goalOverride_ = std::move(rows); }
    void setPaused(bool paused) { paused_ = paused; }

private:
    void addToStart(const Eigen::VectorXd& rows);

    const Controller& component_;
    const RunContext& context_;
    ConstraintSolverTask* solverTask_ = nullptr;  // found at the first sample
    std::unique_ptr<ControlLaw> law_;
    std::unique_ptr<MeasurementSource> measurement_;
    std::unique_ptr<CommandSink> plant_;  // nullptr without a plant
    std::unique_ptr<AdaptiveObserver::Run> estimator_;  // nullptr without an estimator
    std::vector<ControlSample> history_;
    ControlStatistics statistics_;
    std::optional<Eigen::VectorXd> goalOverride_;
    Eigen::VectorXd startRows_;  // y_0: the origin of origin="start" goals, set at the first control sample
    Eigen::VectorXd startSum_;   // the sum of the measurements of the goal's startWindow so far
    long startCount_ = 0;
    bool paused_ = false;
};

}  // namespace soro
