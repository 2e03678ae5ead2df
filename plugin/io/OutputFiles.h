#pragma once
// File helpers of the run's outputs, shared by the io components (WriteState, VTKExporter) and the
// monitors of other layers (ConstraintMonitor, ControllerMonitor).
#include <cstdio>
#include <filesystem>
#include <string>

namespace soro {

class Component;
struct RunContext;

// `filename` made relative to the run's output directory (unless absolute); creates its parent
// directories.
std::filesystem::path resolveOutputPath(const RunContext& context, const std::string& filename);

// Appends `separator` (unless '\0') and v with 17 significant digits ("%.17g").
void appendNumber(std::string& text, double v, char separator = ',');

// An output file written in whole blocks: write() writes the text in one call and flushes it, so a
// reader (or a run that stops) never sees a cut row. Errors throw std::runtime_error naming `owner`.
class OutputFile {
public:
    OutputFile(const Component& owner, const std::filesystem::path& path);
    ~OutputFile();
    OutputFile(const OutputFile&) = delete;
    OutputFile& operator=(const OutputFile&) = delete;
    void write(const std::string& text);
    void close();  // idempotent; throws when closing fails

private:
    const Component& owner_;
    std::filesystem::path path_;
    std::FILE* file_ = nullptr;
};

// Writes `text` to `path` through "<path>.tmp" and a rename, so `path` always holds either the
// previous complete content or the new one.
void writeFileAtomically(const Component& owner, const std::filesystem::path& path, const std::string& text);

}  // namespace soro
