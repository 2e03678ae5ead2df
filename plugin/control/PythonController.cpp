#include "control/PythonController.h"

#include "core/Scene.h"

#include <dlfcn.h>

#include <cmath>
#include <filesystem>
#include <mutex>
#include <sstream>

namespace soro {

namespace {

PythonBridge* bridge = nullptr;
std::mutex bridgeMutex;  // scenes may be loaded in several threads (a sweep)

// The directory of the library this code is in (libsoro), where libsoro_python_embed.so lies.
std::filesystem::path findLibraryDirectory() {
    Dl_info info{};
    if (!dladdr(reinterpret_cast<void*>(&requirePythonBridge), &info) || !info.dli_fname) return {};
    return std::filesystem::path(info.dli_fname).parent_path();
}

}  // namespace

void setPythonBridge(PythonBridge* b) {
    std::lock_guard<std::mutex> lock(bridgeMutex);
    bridge = b;
}

PythonBridge& requirePythonBridge() {
    std::unique_lock<std::mutex> lock(bridgeMutex);
    if (bridge) return *bridge;
    // No soro module imported: start the embedded interpreter, which imports it (and so installs
    // the bridge through setPythonBridge, from this thread: the mutex is released meanwhile).
    const std::filesystem::path library = findLibraryDirectory() / "libsoro_python_embed.so";
    std::error_code ec;
    if (!std::filesystem::exists(library, ec))
        throw std::runtime_error("Python is not available: " + library.string() +
                                 " was not built (the build needs python3-dev and pybind11-dev: setup.sh installs them; the "
                                 "sanitizer build has no Python)");
    // RTLD_GLOBAL: the soro Python module, imported next, takes Python's symbols from it.
    void* handle = dlopen(library.c_str(), RTLD_NOW | RTLD_GLOBAL);
    if (!handle) {
        const char* why = dlerror();
        throw std::runtime_error("Python is not available: cannot load " + library.string() + ": " + (why ? why : "unknown error"));
    }
    using StartFunction = const char* (*)();
    auto start = reinterpret_cast<StartFunction>(dlsym(handle, "soro_python_embed_start"));
    if (!start) throw std::runtime_error("Python is not available: " + library.string() + " has no soro_python_embed_start");
    lock.unlock();
    const char* error = start();  // once per process, whichever thread comes first (embed.cpp)
    lock.lock();
    if (error) throw std::runtime_error(std::string("Python is not available: ") + error);
    if (!bridge) throw std::runtime_error("Python is not available: the soro Python module did not install its bridge");
    return *bridge;
}

std::string PythonController::getResolvedFile() const { return file.getLocation().resolvePath(file.get()); }

void PythonController::init(Scene& scene) {
    Controller::init(scene);
    // parameters: name=value pairs of numbers, names Python identifiers.
    parameters_.clear();
    std::istringstream words(parameters.get());
    for (std::string word; words >> word;) {
        const size_t eq = word.find('=');
        const std::string name = word.substr(0, eq);
        bool identifier = !name.empty() && !std::isdigit(static_cast<unsigned char>(name[0]));
        for (char c : name) identifier = identifier && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
        if (eq == std::string::npos || !identifier)
            fail(parameters, "expected name=value pairs (e.g. \"kp=0.5 ki=10\"), got '" + word + "'");
        const std::string text = word.substr(eq + 1);
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !std::isfinite(value))
            fail(parameters, "the value of '" + name + "' is not a finite number: '" + text + "'");
        for (const auto& [other, unused] : parameters_)
            if (other == name) fail(parameters, "'" + name + "' is given twice");
        parameters_.emplace_back(name, value);
    }
    std::error_code ec;
    if (!std::filesystem::is_regular_file(getResolvedFile(), ec)) fail(file, "no Python file '" + getResolvedFile() + "'");
    try {
        requirePythonBridge().checkLaw(*this);
    } catch (const SceneError&) {
        throw;
    } catch (const std::exception& e) {
        fail(className, e.what());
    }
}

std::unique_ptr<ControlLaw> PythonController::makeLaw() const { return requirePythonBridge().makeLaw(*this); }

}  // namespace soro
