#include "core/Diagnostics.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace soro {

std::string SourceLocation::str() const {
    if (file.empty()) return "<command line>";
    if (line <= 0) return file;
    return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

std::string SourceLocation::resolvePath(const std::string& path) const {
    const std::filesystem::path p = path;
    if (p.is_relative() && line > 0) return (std::filesystem::path(file).parent_path() / p).string();
    return p.string();
}

std::string Diagnostic::str() const {
    const char* kind = severity == Severity::Error ? "error" : severity == Severity::Warning ? "warning" : "note";
    return location.str() + ": " + kind + ": " + message;
}

namespace {
std::string joinDiagnostics(const std::vector<Diagnostic>& diagnostics) {
    std::string text;
    for (const auto& d : diagnostics) {
        if (!text.empty()) text += "\n";
        text += d.str();
    }
    return text;
}
}  // namespace

SceneError::SceneError(std::vector<Diagnostic> diagnostics)
    : std::runtime_error(joinDiagnostics(diagnostics)), diagnostics_(std::move(diagnostics)) {}

SceneError::SceneError(const SourceLocation& where, const std::string& message)
    : SceneError(std::vector<Diagnostic>{Diagnostic{Diagnostic::Severity::Error, where, message}}) {}

void Diagnostics::error(const SourceLocation& where, const std::string& message) {
    diagnostics_.push_back({Diagnostic::Severity::Error, where, message});
    ++errorCount_;
}

void Diagnostics::warning(const SourceLocation& where, const std::string& message) {
    diagnostics_.push_back({Diagnostic::Severity::Warning, where, message});
}

void Diagnostics::throwIfErrors() const {
    if (hasErrors()) throw SceneError(diagnostics_);
}

namespace {
// Levenshtein distance, case-insensitive.
size_t editDistance(const std::string& a, const std::string& b) {
    std::vector<size_t> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        size_t diagonal = row[0];
        row[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            size_t above = row[j];
            bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
            diagonal = above;
        }
    }
    return row[b.size()];
}
}  // namespace

std::vector<std::string> closestNames(const std::string& name, const std::vector<std::string>& candidates) {
    // A plausible typo changes at most about a third of the name (and at least 2 characters).
    const size_t limit = std::max<size_t>(2, name.size() / 3);
    std::vector<std::pair<size_t, std::string>> scored;
    for (const auto& c : candidates) {
        size_t d = editDistance(name, c);
        if (d <= limit) scored.emplace_back(d, c);
    }
    std::stable_sort(scored.begin(), scored.end(), [](auto& x, auto& y) { return x.first < y.first; });
    std::vector<std::string> best;
    for (auto& s : scored) {
        if (best.size() == 3) break;
        if (std::find(best.begin(), best.end(), s.second) == best.end()) best.push_back(s.second);
    }
    return best;
}

std::string didYouMean(const std::string& name, const std::vector<std::string>& candidates) {
    auto best = closestNames(name, candidates);
    if (best.empty()) return "";
    std::string text = " (did you mean ";
    for (size_t i = 0; i < best.size(); ++i) {
        if (i > 0) text += i + 1 == best.size() ? " or " : ", ";
        text += "'" + best[i] + "'";
    }
    return text + "?)";
}

}  // namespace soro
