#pragma once
// A component that writes files into the run's output directory (WriteState, VTKExporter, the
// monitors). When the scene is built it checks that no two of them write the same file: two
// writers of one file would interleave or overwrite each other's rows.
#include <string>
#include <vector>

namespace soro {

class AttributeBase;

class OutputWriter {
public:
    virtual ~OutputWriter() = default;
    // A file it writes, as the scene names it (relative to the run's output directory unless
    // absolute), and the attribute that names it (for the error's position).
    struct OutputName {
        std::string file;
        const AttributeBase* attribute;
    };
    virtual std::vector<OutputName> getOutputNames() const = 0;
};

}  // namespace soro
