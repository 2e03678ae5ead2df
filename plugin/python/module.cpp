// soro's Python extension module `soro._soro` (the package is plugin/python/soro; docs/python.md):
// loading scenes with the CLI's diagnostics, running them, and the state of their soft bodies as
// numpy arrays. The GIL is released while soro computes.
#include "constraint/ConstraintSolver.h"
#include "control/Controller.h"
#include "control/Goal.h"
#include "constraint/JacobianAnalysis.h"
#include "fem/PseudoInverse.h"
#include "core/Scene.h"
#include "softbody/MechanicalObject.h"
#include "solver/Simulation.h"

#include "Arrays.h"
#include "ControlLawBridge.h"

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>

namespace py = pybind11;
using soro::python::asArray;
using soro::python::limitColumn;
using soro::python::viewOf;

namespace {

// soro.SceneError (defined in soro/__init__.py): raised with the diagnostics of a scene that does
// not load; its fields are those of the first error.
[[noreturn]] void raiseSceneError(const soro::SceneError& e) {
    const py::object type = py::module_::import("soro").attr("SceneError");
    py::list diagnostics;
    for (const soro::Diagnostic& d : e.diagnostics()) diagnostics.append(d.str());
    const soro::Diagnostic* first = nullptr;
    for (const soro::Diagnostic& d : e.diagnostics())
        if (!first && d.severity == soro::Diagnostic::Severity::Error) first = &d;
    py::object error = first ? type(first->str(), first->location.file, first->location.line, first->location.column, first->message, diagnostics)
                             : type(std::string(e.what()), "", 0, 0, std::string(e.what()), diagnostics);
    PyErr_SetObject(type.ptr(), error.ptr());
    throw py::error_already_set();
}

// The component of type T at `path` of the scene ("Trunk/dofs"), or a KeyError (none there) or a
// TypeError (another kind; `kind` says which kinds are expected) naming it.
template <class T>
const T& findComponentAs(const soro::Scene& scene, const std::string& path, const std::string& kind) {
    const soro::Component* component = scene.findComponent(path);
    if (!component) throw py::key_error("no component '" + path + "' in scene '" + scene.getName() + "'");
    const auto* typed = dynamic_cast<const T*>(component);
    if (!typed) throw py::type_error("'" + path + "' is a " + component->getClassName() + ", not a " + kind);
    return *typed;
}

// "(4, 2)" for an array's shape.
std::string shapeText(const py::array& a) {
    std::string text = "(";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) text += (d ? ", " : "") + std::to_string(a.shape(d));
    return text + (a.ndim() == 1 ? ",)" : ")");
}

// A Simulation with the Scene it runs (kept alive by the Python Scene object it was made from).
class PySimulation {
public:
    explicit PySimulation(soro::Scene& scene) : scene_(scene), simulation_(scene) {}

    py::dict run(std::optional<double> duration, std::optional<long> samples, std::optional<std::string> output, bool quiet) {
        if (duration && !(std::isfinite(*duration) && *duration > 0))
            throw py::value_error("run: duration must be a positive number of seconds, got " + soro::formatValue(*duration));
        if (samples && *samples < 1) throw py::value_error("run: samples must be at least 1, got " + std::to_string(*samples));
        if (duration && samples) throw py::value_error("run: give duration or samples, not both");
        long count = samples ? *samples : std::lround((duration ? *duration : 1.0) / scene_.getSamplePeriod());  // 1 s: as `soro run`
        // A run begun by step() is continued and ended; otherwise a run of its own.
        if (!simulation_.isRunning()) begin(output, quiet);
        else checkSameOutput("run", output);
        advanceTo(simulation_.getLastSample() + count);
        return finish();
    }
    // One or more samples of a run kept open between calls (begun by the first step(), ended by
    // finish(), run() or reset()); its outputs are those of run() over the same samples.
    long step(long samples, std::optional<std::string> output, bool quiet) {
        if (samples < 1) throw py::value_error("step: samples must be at least 1, got " + std::to_string(samples));
        if (!simulation_.isRunning()) begin(output, quiet);
        else checkSameOutput("step", output);
        advanceTo(simulation_.getLastSample() + samples);
        return simulation_.getLastSample();
    }
    py::dict finish() {
        if (!simulation_.isRunning()) throw py::value_error("finish: no run in progress (step() begins one)");
        soro::RunSummary summary;
        {
            py::gil_scoped_release release;
            summary = simulation_.end();
        }
        py::dict result;
        result["samples"] = summary.samples;
        result["simulated_time"] = summary.simulatedTime;
        result["wall_seconds"] = summary.wallSeconds;
        result["output"] = output_;
        return result;
    }
    bool isRunning() const { return simulation_.isRunning(); }
    void reset() { simulation_.reset(); }
    double getTime() const { return simulation_.getState().getTime(); }
    long getSample() const { return std::lround(getTime() / scene_.getSamplePeriod()); }
    // A read-only view (Arrays.h), n x 3, of the node positions (&SoftBodyState::x) or velocities
    // (&SoftBodyState::v) of the MechanicalObject at path in the current State.
    py::array_t<double> nodeValues(const std::string& path, Eigen::VectorXd soro::SoftBodyState::*field) const {
        const soro::MechanicalObject& object = findMechanicalObject(path);
        std::shared_ptr<const SimTK::State> state = simulation_.shareState();
        const Eigen::VectorXd& values = object.getState(*state).*field;  // before the State moves into the view
        return viewOf(values, std::move(state), 3);
    }
    // Sets the node positions (mm) or velocities (mm/s) of the MechanicalObject at path in the
    // current state, e.g. to start the next run from a chosen state.
    void setNodeValues(const std::string& path, const py::array_t<double, py::array::c_style | py::array::forcecast>& values,
                       bool positions) {
        const soro::MechanicalObject& object = findMechanicalObject(path);
        const char* what = positions ? "set_positions" : "set_velocities";
        const py::ssize_t n = object.getNodeCount();
        if (values.ndim() != 2 || values.shape(0) != n || values.shape(1) != 3)
            throw py::value_error(std::string(what) + ": " + object.describe() + " has " + std::to_string(n) + " nodes: expected an array of shape (" +
                                  std::to_string(n) + ", 3), got " + shapeText(values));
        const double* data = values.data();
        for (py::ssize_t i = 0; i < 3 * n; ++i)
            if (!std::isfinite(data[i]))
                throw py::value_error(std::string(what) + ": " + object.describe() + ": node " + std::to_string(i / 3) + " has a non-finite value (" +
                                      soro::formatValue(data[i]) + ")");
        SimTK::State state = simulation_.getState();
        soro::SoftBodyState& body = object.updState(state);
        (positions ? body.x : body.v) = Eigen::Map<const Eigen::VectorXd>(data, 3 * n);
        simulation_.setState(state);
    }

    // The command of the actuator at path for the next runs (until changed): a displacement target
    // (a cable's shortening, mm; a cavity's volume growth, mm3) or a force (tension, mN; pressure,
    // kPa), as its value/valueType attributes would.
    void setCommand(const std::string& path, std::optional<double> displacement, std::optional<double> force) {
        const soro::Actuator* cable = &findComponentAs<soro::Actuator>(scene_, path, "CableConstraint, CableActuator or SurfacePressureConstraint");
        const soro::Actuator::Units units = cable->getUnits();
        if (displacement.has_value() == force.has_value())
            throw py::value_error("set_command: give displacement (" + std::string(units.displacement) + ") or force (" + units.force + ") for " +
                                  cable->describe() + ", exactly one");
        const double value = displacement ? *displacement : *force;
        if (!std::isfinite(value))
            throw py::value_error("set_command: the " + std::string(displacement ? "displacement" : "force") + " for " + cable->describe() +
                                  " is not finite (" + soro::formatValue(value) + " " + (displacement ? units.displacement : units.force) + ")");
        findSolverOf(*cable);  // a cable driven by no ConstraintSolver: an error now, not at the run
        soro::ActuatorCommand command;
        command.kind = displacement ? soro::ActuatorCommand::Kind::Displacement : soro::ActuatorCommand::Kind::Force;
        command.value = value;
        commands_[cable] = command;
        if (simulation_.isRunning()) applyCommands(simulation_);  // a run in progress: from its next sample
    }
    void clearCommands() { commands_.clear(); }

    // The goal rows y_d (mm) of the controller at path for its next control samples (None: its
    // goal link again), as ControllerTask::setGoal.
    void setGoal(const std::string& path, const std::optional<Eigen::VectorXd>& rows) {
        const auto* controller = &findComponentAs<soro::Controller>(scene_, path, "controller");
        if (rows) {
            const long expected = controller->getSolver().getEffectorRowCount();
            if (rows->size() != expected)
                throw py::value_error("set_goal: " + controller->describe() + " controls " + std::to_string(expected) + " effector rows, got " +
                                      std::to_string(rows->size()) + " values");
            for (Eigen::Index i = 0; i < rows->size(); ++i)
                if (!std::isfinite((*rows)[i]))
                    throw py::value_error("set_goal: row " + std::to_string(i) + " of the goal of " + controller->describe() +
                                          " is not finite (" + soro::formatValue((*rows)[i]) + ")");
        }
        goals_[controller] = rows;
        if (simulation_.isRunning()) applyCommands(simulation_);
    }
    // Begins a run without taking a sample beyond the current one (its constraint space and
    // state are then those of the current sample); step() continues it.
    void start(std::optional<std::string> output, bool quiet) {
        if (simulation_.isRunning()) throw py::value_error("start: a run into '" + output_ + "' is in progress; finish() it first");
        begin(output, quiet);
    }

    // The constraint space of the ConstraintSolver at path at the last sample of the current or
    // last run (ConstraintSpace.h), as read-only views of it (Arrays.h).
    py::dict constraintSpace(const std::string& path) const {
        const auto& solver = findComponentAs<soro::ConstraintSolver>(scene_, path, "ConstraintSolver");
        const auto* task = dynamic_cast<const soro::ConstraintSolverTask*>(simulation_.findTask(solver));
        if (!task) throw py::value_error(solver.describe() + " has no constraint space yet: it is computed by run()");
        const std::shared_ptr<const soro::ConstraintSpace> space = task->shareConstraintSpace();
        const soro::ConstraintSpace& c = *space;
        py::dict d;
        d["sample"] = c.sample;
        d["time"] = c.time;
        py::list actuators;
        for (const soro::Actuator* a : c.actuators) actuators.append(a->getPath());
        d["actuators"] = actuators;
        d["W_aa"] = viewOf(c.Waa, space);
        d["W_ea"] = viewOf(c.Wea, space);
        d["delta_a_free"] = viewOf(c.deltaAFree, space);
        d["delta_e_free"] = viewOf(c.deltaEFree, space);
        d["delta_a"] = viewOf(c.deltaA, space);
        d["delta_e"] = viewOf(c.deltaE, space);
        d["lambda"] = viewOf(c.lambda, space);
        d["cable_length"] = viewOf(c.cableLength, space);
        d["effector_goal"] = viewOf(c.effectorGoal, space);
        d["saturated"] = c.saturated;
        // The Jacobian J = W_ea W_aa^+ (Eq. 12) and singular values, as the ConstraintMonitor
        // reports them: computed here, and viewed in the report that holds them.
        if (c.Wea.size() > 0 && c.Waa.size() > 0) {
            const auto report = std::make_shared<const soro::JacobianReport>(soro::analyzeJacobian(c.Wea, c.Waa));
            d["J"] = viewOf(report->J, report);
            d["singular_values_W_ea"] = viewOf(report->Wea.singularValues, report);
            d["singular_values_J"] = viewOf(report->Jac.singularValues, report);
        }
        d["stability"] = c.stability;
        return d;
    }

private:
    // Begins a run into `output` (default soro-out/<scene name>), the commands and goals set from
    // Python given to their tasks before the first sample.
    void begin(const std::optional<std::string>& output, bool quiet) {
        soro::RunOptions options;
        output_ = output ? *output : (std::filesystem::path("soro-out") / scene_.getName()).string();
        options.outputDirectory = output_;
        options.quiet = quiet;
        options.onStart = [this](soro::Simulation& simulation) { applyCommands(simulation); };
        py::gil_scoped_release release;
        simulation_.begin(options);  // soro::RuntimeError -> soro.RunError (registered below)
    }
    void advanceTo(long sample) {
        py::gil_scoped_release release;
        simulation_.advanceTo(sample);
    }
    void checkSameOutput(const char* what, const std::optional<std::string>& output) const {
        if (output && *output != output_)
            throw py::value_error(std::string(what) + ": a run into '" + output_ + "' is in progress; finish() it before one into '" +
                                  *output + "'");
    }
    void applyCommands(soro::Simulation& simulation) const {
        for (const auto& [cable, command] : commands_) {
            const auto [solver, index] = findSolverOf(*cable);
            auto* task = dynamic_cast<soro::ConstraintSolverTask*>(simulation.findTask(*solver));
            if (!task) throw std::runtime_error(solver->describe() + " has no sample task in this run");
            task->setCommand(index, command);
        }
        for (const auto& [controller, rows] : goals_) {
            auto* task = dynamic_cast<soro::ControllerTask*>(simulation.findTask(*controller));
            if (!task) throw std::runtime_error(controller->describe() + " has no sample task in this run");
            task->setGoal(rows);
        }
    }

    const soro::MechanicalObject& findMechanicalObject(const std::string& path) const {
        return findComponentAs<soro::MechanicalObject>(scene_, path, "MechanicalObject");
    }
    // The ConstraintSolver driving `cable`, and the cable's index among its actuators.
    std::pair<const soro::ConstraintSolver*, int> findSolverOf(const soro::Actuator& cable) const {
        for (const soro::Component* c : scene_.getComponents())
            if (const auto* solver = dynamic_cast<const soro::ConstraintSolver*>(c)) {
                const std::vector<const soro::Actuator*>& actuators = solver->getActuators();
                for (size_t i = 0; i < actuators.size(); ++i)
                    if (actuators[i] == &cable) return {solver, static_cast<int>(i)};
            }
        throw py::value_error(cable.describe() + " is driven by no ConstraintSolver");
    }

    soro::Scene& scene_;
    soro::Simulation simulation_;
    std::map<const soro::Actuator*, soro::ActuatorCommand> commands_;
    std::map<const soro::Controller*, std::optional<Eigen::VectorXd>> goals_;
    std::string output_;  // of the current or last run
};

std::unique_ptr<soro::Scene> load(const std::string& path, const std::optional<py::dict>& set, const std::vector<std::string>& plugins) {
    soro::SceneOptions options;
    options.pluginDirectories = plugins;
    if (set) {
        for (const auto& [key, value] : *set) {
            if (!py::isinstance<py::str>(key)) throw py::type_error("load: the keys of set are attribute paths (str), e.g. 'Robot/fem.youngModulus'");
            // Numbers and sequences of numbers as the XML would spell them.
            std::string text;
            if (py::isinstance<py::str>(value)) text = value.cast<std::string>();
            else if (py::isinstance<py::sequence>(value)) {
                for (const py::handle item : value.cast<py::sequence>()) text += (text.empty() ? "" : " ") + py::str(item).cast<std::string>();
            } else text = py::str(value).cast<std::string>();
            // Diagnostics about it point at "set['PATH']" (the CLI's: "--set PATH=VALUE").
            const std::string name = key.cast<std::string>();
            const soro::SourceLocation where{"set['" + name + "']", 0, 0};
            options.overrides.push_back({name, text, where, where});
        }
    }
    try {
        py::gil_scoped_release release;
        return soro::Scene::loadFile(path, options);
    } catch (const soro::SceneError& e) {
        py::gil_scoped_acquire acquire;
        raiseSceneError(e);
    }
}

}  // namespace

PYBIND11_MODULE(_soro, m) {
    m.doc() = "soro: soft-robot simulation and control with real-time FEM (docs/python.md)";
    py::register_exception<soro::RuntimeError>(m, "RunError", PyExc_RuntimeError);
    soro::python::bindControlLaws(m);

    m.def("pinv", [](const Eigen::MatrixXd& A, double rankTolerance) {
              if (!(rankTolerance >= 0)) throw py::value_error("pinv: rank_tolerance must be >= 0, got " + soro::formatValue(rankTolerance));
              return asArray(soro::fem::calcPseudoInverse(A, rankTolerance));
          }, py::arg("A"), py::arg("rank_tolerance") = 1e-9,
          "The minimum-norm pseudo-inverse A^+ that soro's controllers use (fem/PseudoInverse.h): singular values at or below "
          "rank_tolerance x the largest dropped; equal bit for bit to the C++ laws' A^+");

    py::class_<soro::Scene>(m, "Scene", "A loaded scene (soro.load)")
        .def_property_readonly("name", &soro::Scene::getName, "The scene's name (its file's stem)")
        .def_property_readonly("dt", &soro::Scene::getSamplePeriod, "The sample period (s)")
        .def("constraint_solvers", [](const soro::Scene& scene) {
                 std::vector<std::string> paths;
                 for (const soro::Component* c : scene.getComponents())
                     if (dynamic_cast<const soro::ConstraintSolver*>(c)) paths.push_back(c->getPath());
                 return paths;
             }, "The paths of the scene's ConstraintSolvers")
        .def("actuator_limits", [](const soro::Scene& scene, const std::string& path) {
                 const auto& solver = findComponentAs<soro::ConstraintSolver>(scene, path, "ConstraintSolver");
                 std::vector<std::string> paths;
                 std::vector<soro::fem::ActuatorLimits> limits;
                 for (const soro::Actuator* cable : solver.getActuators()) {
                     paths.push_back(cable->getPath());
                     limits.push_back(cable->getLimits());
                 }
                 using L = soro::fem::ActuatorLimits;
                 py::dict d;
                 d["actuators"] = paths;
                 d["min_force"] = asArray(limitColumn(limits, &L::minForce));
                 d["max_force"] = asArray(limitColumn(limits, &L::maxForce));
                 d["min_displacement"] = asArray(limitColumn(limits, &L::minDisplacement));
                 d["max_displacement"] = asArray(limitColumn(limits, &L::maxDisplacement));
                 d["max_displacement_variation"] = asArray(limitColumn(limits, &L::maxDisplacementVariation));
                 return d;
             }, py::arg("path"),
             "The limits of the cables of the ConstraintSolver at path, in its order: actuators (paths), min_force, max_force "
             "(mN), min_displacement (-maxNegativeDisp), max_displacement (maxPositiveDisp, mm), max_displacement_variation "
             "(mm per sample); infinite where not given")
        .def("goal_positions", [](const soro::Scene& scene, const std::string& path, double time) {
                 const auto& goal = findComponentAs<soro::Goal>(scene, path, "goal (EffectorGoal, CircleTrajectory, WaypointTrajectory)");
                 const std::vector<soro::Vec3> points = goal.calcPositions(time);
                 Eigen::VectorXd flat(3 * static_cast<Eigen::Index>(points.size()));
                 for (size_t i = 0; i < points.size(); ++i)
                     for (int j = 0; j < 3; ++j) flat[3 * static_cast<Eigen::Index>(i) + j] = points[i][j];
                 return asArray(flat, 3);
             }, py::arg("path"), py::arg("time") = 0.0,
             "The positions (n x 3, mm) of the goal component at path at time (s): World, or offsets from the start with origin='start'");

    m.def("load", &load, py::arg("path"), py::arg("set") = py::none(), py::arg("plugins") = std::vector<std::string>{},
          "Loads a scene file; set={'Robot/fem.youngModulus': 150, ...} overrides attributes as `soro run --set` does; "
          "plugins: directories searched for RequiredPlugin libraries. Raises soro.SceneError.");

    py::class_<PySimulation>(m, "Simulation", "Runs a scene (as `soro run`)")
        .def(py::init<soro::Scene&>(), py::arg("scene"), py::keep_alive<1, 2>())
        .def("run", &PySimulation::run, py::arg("duration") = py::none(), py::arg("samples") = py::none(), py::arg("output") = py::none(),
             py::arg("quiet") = true,
             "Runs from the current state for a duration (s) or a number of samples (default: 1 s, as `soro run`), writing the "
             "scene's outputs into output (default soro-out/<scene name>); a run begun by step() is continued and ended. Raises soro.RunError when a sample fails (the last "
             "good state is written, and is the simulation's state).")
        .def("step", &PySimulation::step, py::arg("samples") = 1, py::arg("output") = py::none(), py::arg("quiet") = true,
             "Takes samples (default 1) of a run kept open between calls, begun by the first step() (outputs into output, "
             "default soro-out/<scene name>) and ended by finish(), run() or reset(); returns the index of the last sample. "
             "Its outputs are those of run() over the same samples. Raises soro.RunError as run() does (the run is then ended).")
        .def("finish", &PySimulation::finish, "Ends the run begun by step() (outputs closed); returns the summary as run() does")
        .def_property_readonly("running", &PySimulation::isRunning, "Whether a run begun by step() is in progress")
        .def("reset", &PySimulation::reset, "Back to the scene's initial state (time 0); a run in progress is ended first")
        .def_property_readonly("time", &PySimulation::getTime, "Simulated time (s)")
        .def_property_readonly("sample", &PySimulation::getSample, "Index of the current sample (0: the initial state)")
        .def("positions", [](const PySimulation& s, const std::string& path) { return s.nodeValues(path, &soro::SoftBodyState::x); },
             py::arg("path"), "Node positions (n x 3, mm) of the MechanicalObject at path, a read-only view")
        .def("velocities", [](const PySimulation& s, const std::string& path) { return s.nodeValues(path, &soro::SoftBodyState::v); },
             py::arg("path"), "Node velocities (n x 3, mm/s) of the MechanicalObject at path, a read-only view")
        .def("set_positions", [](PySimulation& s, const std::string& path, const py::array_t<double, py::array::c_style | py::array::forcecast>& x) {
                 s.setNodeValues(path, x, true);
             }, py::arg("path"), py::arg("positions"), "Sets the node positions (n x 3, mm) of the MechanicalObject at path in the current state")
        .def("set_velocities", [](PySimulation& s, const std::string& path, const py::array_t<double, py::array::c_style | py::array::forcecast>& v) {
                 s.setNodeValues(path, v, false);
             }, py::arg("path"), py::arg("velocities"), "Sets the node velocities (n x 3, mm/s) of the MechanicalObject at path in the current state")
        .def("set_command", &PySimulation::setCommand, py::arg("path"), py::kw_only(), py::arg("displacement") = py::none(),
             py::arg("force") = py::none(),
             "The command of the cable at path from the next run() on: displacement= (shortening target, mm) or force= "
             "(tension, mN), within the cable's limits as its own value would be; a controller of the scene overrides it")
        .def("clear_commands", &PySimulation::clearCommands, "Back to the scene's own cable commands from the next run()")
        .def("set_goal", &PySimulation::setGoal, py::arg("path"), py::arg("rows"),
             "The goal rows y_d (mm, one per effector row) of the controller at path from its next control sample on (in a run "
             "in progress, or from the next run); None: the controller's goal link again")
        .def("start", &PySimulation::start, py::arg("output") = py::none(), py::arg("quiet") = true,
             "Begins a run (outputs into output, default soro-out/<scene name>) taking only the current sample: its state and "
             "constraint space are then readable before step() continues it")
        .def("constraint_space", &PySimulation::constraintSpace, py::arg("path"),
             "The constraint space of the ConstraintSolver at path at the last sample run: W_aa (m x m, mm/mN), W_ea (e x m), "
             "delta_a_free, delta_e_free, delta_a (mm), delta_e (mm), lambda (mN), cable_length (mm), effector_goal, saturated, "
             "stability, sample, time, actuators (paths); with actuators and effectors J = W_ea W_aa^+ (mm/mm), "
             "singular_values_W_ea, singular_values_J");
}
