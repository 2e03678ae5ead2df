#pragma once
// Compiler-style diagnostics for scenes: every message names the file, line and column, and
// speaks scene language ("PinJoint 'hinge': unknown attribute 'axsi' (did you mean 'axis'?)").
// Loading collects as many errors as it can in one Diagnostics object, then throws SceneError.
#include "core/SourceLocation.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace soro {

struct Diagnostic {
    enum class Severity { Error, Warning, Note };
    Severity severity = Severity::Error;
    SourceLocation location;
    std::string message;

    // "file:line:col: error: message".
    std::string str() const;
};

// Thrown when a scene cannot be loaded; carries every diagnostic found so far.
class SceneError : public std::runtime_error {
public:
    explicit SceneError(std::vector<Diagnostic> diagnostics);
    SceneError(const SourceLocation& where, const std::string& message);
    const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

private:
    std::vector<Diagnostic> diagnostics_;
};

class Diagnostics {
public:
    void error(const SourceLocation& where, const std::string& message);
    void warning(const SourceLocation& where, const std::string& message);
    bool hasErrors() const { return errorCount_ > 0; }
    const std::vector<Diagnostic>& all() const { return diagnostics_; }
    // Throws SceneError with everything collected if any error was reported.
    void throwIfErrors() const;

private:
    std::vector<Diagnostic> diagnostics_;
    int errorCount_ = 0;
};

// The candidates closest to `name` (edit distance, case-insensitive), best first, at most 3,
// only those close enough to be a plausible typo.
std::vector<std::string> closestNames(const std::string& name, const std::vector<std::string>& candidates);

// " (did you mean 'a' or 'b'?)" or "" when nothing is close.
std::string didYouMean(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace soro
