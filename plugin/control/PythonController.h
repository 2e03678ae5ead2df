#pragma once
// A controller whose law is a Python class (docs/python.md, "Control laws in Python"):
//
//   <PythonController name="controller" file="cpc_law.py" class="CPC" parameters="mu=0.12"
//                     period="0.03" startTime="1.5" goal="@goal" .../>
//
// The class derives from soro.ControlLaw; one instance per run is made with the parameters as
// keyword arguments (CPC(mu=0.12)), and its compute(ctx) is called at every control sample with
// what a C++ ControlLaw gets (ControlContext: time, sample, measured and desired effector rows,
// W_ea, W_aa, lambda, delta_a, the limits). It returns {"force": ...}, {"force_increment": ...},
// {"displacement": ...} or {"displacement_increment": ...} (m values), or None to hold; the
// ControllerTask then saturates, monitors and sends them as for every controller (Controller.h).
//
// Python is reached through a PythonBridge: the `soro` Python module installs one when it is
// imported (a scene loaded from Python); `soro run` has none, so the first PythonController loads
// the embedded interpreter (libsoro_python_embed.so, next to libsoro), which imports the module.
// libsoro itself does not link Python.
#include "control/Controller.h"

#include <string>
#include <utility>
#include <vector>

namespace soro {

class PythonController : public Controller {
public:
    Attr<std::string> file{this, "file", "", "", "The Python file defining the law's class (relative to the scene file)",
                           Check().required()};
    Attr<std::string> className{this, "class", "", "", "The law's class in that file: a subclass of soro.ControlLaw", Check().required()};
    Attr<std::string> parameters{this, "parameters", "", "",
                                 "Keyword arguments of the class's constructor as name=value pairs of numbers, e.g. \"kp=0.5 ki=10\""};

    void init(Scene& scene) override;
    std::unique_ptr<ControlLaw> makeLaw() const override;

    // The file's path resolved against the scene file's directory.
    std::string getResolvedFile() const;
    // The parameters, parsed at init.
    const std::vector<std::pair<std::string, double>>& getParameters() const { return parameters_; }

private:
    std::vector<std::pair<std::string, double>> parameters_;
};

// The boundary to Python (implemented by the soro Python module, plugin/python).
class PythonBridge {
public:
    virtual ~PythonBridge() = default;
    // Imports the controller's file and finds its class; throws std::runtime_error saying what is
    // wrong (no such file or class, not a soro.ControlLaw, a Python error while importing).
    virtual void checkLaw(const PythonController& controller) = 0;
    // A new instance of the class for one run.
    virtual std::unique_ptr<ControlLaw> makeLaw(const PythonController& controller) = 0;
};

// Installed by the soro Python module when imported (nullptr to remove).
void setPythonBridge(PythonBridge* bridge);
// The bridge; without one, loads the embedded interpreter, which imports the module. Throws
// std::runtime_error when Python cannot be started (not built, library or package not found).
PythonBridge& requirePythonBridge();

}  // namespace soro
