// libsoro_python_embed.so: the Python interpreter embedded in the `soro` command, loaded at run
// time by the first PythonController of a scene run outside Python (control/PythonController.cpp,
// requirePythonBridge). It starts Debian's Python (the libpython the module was built for), puts
// the soro package on sys.path and imports it, which installs the bridge; then it releases the GIL,
// which soro's threads take whenever they call a law.
#include <pybind11/embed.h>

#include <dlfcn.h>

#include <filesystem>
#include <mutex>
#include <string>

namespace py = pybind11;

namespace {

// Where the soro package is, from this library's directory: the build tree (build/lib ->
// build/python) or the install tree (<prefix>/lib -> <prefix>/lib/python3.X/dist-packages; from
// <prefix>/lib/<multiarch> too).
std::string findPackageDirectory() {
    Dl_info info{};
    if (!dladdr(reinterpret_cast<void*>(&findPackageDirectory), &info) || !info.dli_fname) return {};
    const std::filesystem::path lib = std::filesystem::path(info.dli_fname).parent_path();
    for (const std::filesystem::path& candidate : {lib.parent_path() / "python", lib / SORO_PYTHON_SITE_SUBDIR, lib.parent_path() / SORO_PYTHON_SITE_SUBDIR}) {
        std::error_code ec;
        if (std::filesystem::exists(candidate / "soro" / "__init__.py", ec)) return candidate.string();
    }
    return {};
}

}  // namespace

// nullptr once Python runs with the soro module imported; otherwise what went wrong.
extern "C" __attribute__((visibility("default"))) const char* soro_python_embed_start() {
    static std::once_flag once;
    static std::string error;
    std::call_once(once, [] {
        if (Py_IsInitialized()) return;  // inside a Python process: the module is already there
        py::initialize_interpreter(/*init_signal_handlers=*/false);  // Ctrl-C stays soro's
        try {
            const std::string directory = findPackageDirectory();
            if (!directory.empty()) py::module_::import("sys").attr("path").attr("insert")(0, directory);
            py::module_::import("soro");
        } catch (const std::exception& e) {
            error = std::string("importing the soro Python package failed: ") + e.what();
        }
        PyEval_SaveThread();  // the GIL released for good: soro's threads take it when they call Python
    });
    return error.empty() ? nullptr : error.c_str();
}
