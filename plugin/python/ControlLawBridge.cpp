#include "ControlLawBridge.h"

#include "Arrays.h"
#include "constraint/JacobianAnalysis.h"
#include "control/PythonController.h"

#include <pybind11/stl.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>

namespace py = pybind11;

namespace soro::python {

namespace {

// What compute(ctx) sees: the ControlContext of the current call (valid during that call only).
// Its arrays are soro's values in arrays kept for the run, one per field, read-only for Python and
// refreshed in place when read: no allocation per sample (numpy's allocations are most of the cost
// of a small law), and nothing that can dangle. A law keeping a value across samples copies it
// (np.array(ctx.W_ea)).
class ContextView {
public:
    enum Field { Measured, Goal, Wea, Waa, Jacobian, DeltaE, DeltaA, Lambda, DeltaAFree, DeltaEFree, CableLength, EffectorWeight,
                 MinForce, MaxForce, MinDisplacement, MaxDisplacement, MaxDisplacementVariation, FieldCount };

    explicit ContextView(const std::string& owner) : owner_(owner) {}
    void point(const ControlContext* context) { context_ = context; }
    const ControlContext& get() const {
        if (!context_) throw py::value_error(owner_ + ": a ControlContext is valid only during the compute() call it was given to");
        return *context_;
    }
    // The field's array, holding `values` (a vector: columns = 0).
    py::array fill(Field field, const double* values, py::ssize_t rows, py::ssize_t columns) {
        Slot& slot = slots_[field];
        if (!slot.array || slot.rows != rows || slot.columns != columns) {
            py::array_t<double, py::array::f_style> array =
                columns ? py::array_t<double, py::array::f_style>({rows, columns}) : py::array_t<double, py::array::f_style>(rows);
            slot.data = array.mutable_data();
            slot.array = readOnly(array);
            slot.rows = rows;
            slot.columns = columns;
        }
        std::copy(values, values + rows * std::max<py::ssize_t>(columns, 1), slot.data);
        return slot.array;
    }
    py::array fill(Field field, const Eigen::MatrixXd& values) { return fill(field, values.data(), values.rows(), values.cols()); }
    py::array fill(Field field, const Eigen::VectorXd& values) { return fill(field, values.data(), values.size(), 0); }
    py::array limit(Field field, double ActuatorLimits::*member) { return fill(field, limitColumn(get().limits, member)); }

private:
    struct Slot {
        py::array array;
        double* data = nullptr;
        py::ssize_t rows = -1, columns = -1;
    };
    const ControlContext* context_ = nullptr;
    std::string owner_;
    Slot slots_[FieldCount];
};

// The command kinds compute() may return, by their key.
struct CommandKey {
    const char* name;
    ActuatorCommand::Kind kind;
    bool increment;  // added to lambda_k (force) or delta_a,k (displacement)
};
constexpr CommandKey commandKeys[] = {{"force", ActuatorCommand::Kind::Force, false},
                                      {"force_increment", ActuatorCommand::Kind::Force, true},
                                      {"displacement", ActuatorCommand::Kind::Displacement, false},
                                      {"displacement_increment", ActuatorCommand::Kind::Displacement, true}};

// One run's instance of a Python law.
class PythonLaw final : public ControlLaw {
public:
    PythonLaw(const PythonController& controller, py::object instance)
        : who_(controller.describe()), instance_(std::move(instance)), compute_(instance_.attr("compute")) {
        // One context object for the run, pointed at each sample's ControlContext during compute().
        auto view = std::make_unique<ContextView>(who_);
        view_ = view.get();
        viewObject_ = py::cast(view.release(), py::return_value_policy::take_ownership);
    }
    ~PythonLaw() override {
        py::gil_scoped_acquire acquire;  // the objects are released with the GIL, from whichever thread
        compute_ = py::object();
        instance_ = py::object();
        viewObject_ = py::object();
    }

    void calcCommands(const ControlContext& context, std::vector<ActuatorCommand>& commands) override {
        py::gil_scoped_acquire acquire;
        limited_ = false;
        view_->point(&context);
        // compute(ctx) through the vectorcall protocol (no argument tuple).
        PyObject* returned = PyObject_CallOneArg(compute_.ptr(), viewObject_.ptr());
        view_->point(nullptr);
        if (!returned) {
            py::error_already_set e;
            throw std::runtime_error(who_ + ": compute() raised " + std::string(e.what()));
        }
        py::object result = py::reinterpret_steal<py::object>(returned);
        parse(result, context, commands);
    }
    bool wereCommandsLimited() const override { return limited_; }

private:
    // None (hold), or a dict with one command key and an optional "limited".
    void parse(const py::object& result, const ControlContext& context, std::vector<ActuatorCommand>& commands) {
        if (result.is_none()) return;  // commands preset to HoldForce
        // The start of every error message (built only for one).
        const auto at = [&] { return who_ + ": compute() at sample " + std::to_string(context.sample); };
        if (!py::isinstance<py::dict>(result))
            throw std::runtime_error(at() + " returned a " + std::string(py::str(result.get_type().attr("__name__"))) +
                                     "; expected None or a dict with one of force, force_increment, displacement, displacement_increment");
        const py::dict d = result.cast<py::dict>();
        const CommandKey* chosen = nullptr;
        py::object values;
        for (const auto& [key, value] : d) {
            const std::string name = py::str(key);
            if (name == "limited") {
                limited_ = PyObject_IsTrue(value.ptr()) == 1;
                continue;
            }
            const CommandKey* found = nullptr;
            for (const CommandKey& k : commandKeys)
                if (name == k.name) found = &k;
            if (!found)
                throw std::runtime_error(at() + " returned the key '" + name +
                                         "'; expected one of force, force_increment, displacement, displacement_increment, limited");
            if (chosen) throw std::runtime_error(at() + " returned both '" + std::string(chosen->name) + "' and '" + name + "'; give one");
            chosen = found;
            values = py::reinterpret_borrow<py::object>(value);
        }
        if (!chosen) return;
        const int m = context.actuatorCount();
        py::array_t<double, py::array::c_style | py::array::forcecast> array;
        try {
            array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values);
        } catch (py::error_already_set&) {
        }
        if (!array || array.ndim() > 1 || array.size() != m)
            throw std::runtime_error(at() + ": '" + chosen->name + "' must be " + std::to_string(m) + " numbers (one per actuator), got " +
                                     std::string(py::str(py::repr(values))));
        const Eigen::VectorXd& base = chosen->kind == ActuatorCommand::Kind::Force ? context.lambda() : context.deltaA();
        for (int i = 0; i < m; ++i) {
            const double v = array.data()[i];
            if (!std::isfinite(v))
                throw std::runtime_error(at() + ": '" + chosen->name + "' for actuator " + std::to_string(i) + " (" +
                                         context.observer.actuators[i]->describe() + ") is not finite (" + formatValue(v) + ")");
            commands[i] = {chosen->kind, chosen->increment ? base[i] + v : v};
        }
    }

    std::string who_;
    py::object instance_, compute_;
    ContextView* view_ = nullptr;  // owned by viewObject_
    py::object viewObject_;
    bool limited_ = false;
};

class Bridge final : public PythonBridge {
public:
    void checkLaw(const PythonController& controller) override {
        py::gil_scoped_acquire acquire;
        py::object type = loadClass(controller);
        instantiate(controller, type);  // the constructor's errors at load time
        std::lock_guard<std::mutex> lock(mutex_);
        classes_[&controller] = type;
    }
    std::unique_ptr<ControlLaw> makeLaw(const PythonController& controller) override {
        py::gil_scoped_acquire acquire;
        py::object type;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            auto it = classes_.find(&controller);
            type = it != classes_.end() ? it->second : py::object();
        }
        if (!type) type = loadClass(controller);
        return std::make_unique<PythonLaw>(controller, instantiate(controller, type));
    }
    // At interpreter exit: the classes released while Python still runs.
    void clear() {
        std::lock_guard<std::mutex> lock(mutex_);
        classes_.clear();
    }

private:
    // The class named by the controller, from its file (executed as the module soro_law_<stem>;
    // the file's directory put on sys.path so that it can import its neighbours).
    static py::object loadClass(const PythonController& controller) {
        const std::filesystem::path file = std::filesystem::absolute(controller.getResolvedFile());
        try {
            py::module_ sys = py::module_::import("sys");
            const std::string directory = file.parent_path().string();
            py::list path = sys.attr("path");
            if (!path.contains(directory)) path.insert(0, directory);
            py::module_ util = py::module_::import("importlib.util");
            py::object spec = util.attr("spec_from_file_location")("soro_law_" + file.stem().string(), file.string());
            if (spec.is_none()) throw std::runtime_error("'" + file.string() + "' cannot be imported as a Python module");
            // Registered in sys.modules as soro_law_<stem> (as importlib's recipe does: classes
            // defined in it then pickle and introspect as usual).
            py::object module = util.attr("module_from_spec")(spec);
            sys.attr("modules")[spec.attr("name")] = module;
            spec.attr("loader").attr("exec_module")(module);
            const std::string name = controller.className.get();
            if (!py::hasattr(module, name.c_str())) throw std::runtime_error("'" + file.string() + "' defines no '" + name + "'");
            py::object type = module.attr(name.c_str());
            py::object base = py::module_::import("soro").attr("ControlLaw");
            if (!PyType_Check(type.ptr()) || !PyObject_IsSubclass(type.ptr(), base.ptr()))
                throw std::runtime_error("'" + name + "' in '" + file.string() + "' is not a class derived from soro.ControlLaw");
            return type;
        } catch (py::error_already_set& e) {
            throw std::runtime_error("importing '" + file.string() + "' raised " + std::string(e.what()));
        }
    }
    static py::object instantiate(const PythonController& controller, const py::object& type) {
        py::dict kwargs;
        for (const auto& [name, value] : controller.getParameters()) kwargs[py::str(name)] = value;
        try {
            py::object instance = type(**kwargs);
            if (!py::hasattr(instance, "compute")) throw std::runtime_error(controller.className.get() + " has no compute(ctx) method");
            return instance;
        } catch (py::error_already_set& e) {
            throw std::runtime_error(controller.className.get() + "(" + controller.parameters.get() + ") raised " + std::string(e.what()));
        }
    }

    std::mutex mutex_;
    std::map<const PythonController*, py::object> classes_;  // by the controller that checked it
};

Bridge* theBridge = nullptr;

}  // namespace

void bindControlLaws(py::module_& m) {
    py::class_<ContextView>(m, "ControlContext",
                            "What a soro.ControlLaw's compute(ctx) sees at a control sample (valid during that call). Its arrays are "
                            "read-only and refreshed in place at every sample: copy one to keep it (np.array(ctx.W_ea))")
        .def_property_readonly("sample", [](const ContextView& c) { return c.get().sample; }, "k, the sample's index")
        .def_property_readonly("time", [](const ContextView& c) { return c.get().time; }, "t_k (s)")
        .def_property_readonly("dt", [](const ContextView& c) { return c.get().dt; }, "The sampling period T of the controller (s)")
        .def_property_readonly("measured", [](ContextView& c) { return c.fill(ContextView::Measured, c.get().measured.rows); },
                               "y_k: the measured effector rows (e, mm)")
        .def_property_readonly("measured_time", [](const ContextView& c) { return c.get().measured.time; }, "When y_k was measured (s)")
        .def_property_readonly("goal", [](ContextView& c) { return c.fill(ContextView::Goal, c.get().goal); }, "y_d(t_k): the goal rows (e, mm)")
        .def_property_readonly("W_ea", [](ContextView& c) { return c.fill(ContextView::Wea, c.get().Wea()); }, "W_ea (e x m, mm/mN)")
        .def_property_readonly("W_aa", [](ContextView& c) { return c.fill(ContextView::Waa, c.get().Waa()); }, "W_aa (m x m, mm/mN)")
        .def_property_readonly("J", [](ContextView& c) { return c.fill(ContextView::Jacobian, analyzeJacobian(c.get().Wea(), c.get().Waa()).J); },
                               "J = W_ea W_aa^+ (Eq. 12, e x m, mm/mm)")
        .def_property_readonly("delta_e", [](ContextView& c) { return c.fill(ContextView::DeltaE, c.get().deltaE()); },
                               "The model's effector rows (e, mm)")
        .def_property_readonly("delta_a", [](ContextView& c) { return c.fill(ContextView::DeltaA, c.get().deltaA()); },
                               "The cables' shortenings delta_a,k (m, mm)")
        .def_property_readonly("lambda_", [](ContextView& c) { return c.fill(ContextView::Lambda, c.get().lambda()); },
                               "The cables' tensions lambda_k (m, mN); lambda_ because lambda is a Python keyword")
        .def_property_readonly("delta_a_free", [](ContextView& c) { return c.fill(ContextView::DeltaAFree, c.get().observer.deltaAFree); },
                               "delta_a of the free configuration (m, mm)")
        .def_property_readonly("delta_e_free", [](ContextView& c) { return c.fill(ContextView::DeltaEFree, c.get().observer.deltaEFree); },
                               "delta_e of the free configuration (e, mm)")
        .def_property_readonly("cable_length", [](ContextView& c) { return c.fill(ContextView::CableLength, c.get().observer.cableLength); },
                               "The cables' lengths (m, mm)")
        .def_property_readonly("effector_weight", [](ContextView& c) { return c.fill(ContextView::EffectorWeight, c.get().observer.effectorWeight); },
                               "The PositionEffectors' weight of each row (e)")
        .def_property_readonly("saturated", [](const ContextView& c) { return readOnly(asArray(c.get().observer.saturated)); },
                               "Per actuator: the solver held it at a limit at sample k (m, bool)")
        .def_property_readonly("actuators", [](const ContextView& c) {
                                   std::vector<std::string> paths;
                                   for (const Actuator* a : c.get().observer.actuators) paths.push_back(a->getPath());
                                   return paths;
                               }, "The actuators' paths, in the arrays' order")
        .def_property_readonly("min_force", [](ContextView& c) { return c.limit(ContextView::MinForce, &ActuatorLimits::minForce); },
                               "minForce of each actuator (m, mN; -inf when not given)")
        .def_property_readonly("max_force", [](ContextView& c) { return c.limit(ContextView::MaxForce, &ActuatorLimits::maxForce); },
                               "maxForce of each actuator (m, mN; inf when not given)")
        .def_property_readonly("min_displacement",
                               [](ContextView& c) { return c.limit(ContextView::MinDisplacement, &ActuatorLimits::minDisplacement); },
                               "-maxNegativeDisp of each actuator (m, mm)")
        .def_property_readonly("max_displacement",
                               [](ContextView& c) { return c.limit(ContextView::MaxDisplacement, &ActuatorLimits::maxDisplacement); },
                               "maxPositiveDisp of each actuator (m, mm)")
        .def_property_readonly("max_displacement_variation",
                               [](ContextView& c) { return c.limit(ContextView::MaxDisplacementVariation, &ActuatorLimits::maxDisplacementVariation); },
                               "maxDispVariation of each actuator (m, mm per sample)");

    theBridge = new Bridge();  // lives as long as the process; its Python objects are cleared at exit
    setPythonBridge(theBridge);
    py::module_::import("atexit").attr("register")(py::cpp_function([] {
        setPythonBridge(nullptr);
        theBridge->clear();
    }));
}

}  // namespace soro::python
