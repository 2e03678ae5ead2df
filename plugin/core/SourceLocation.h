#pragma once
#include <string>

namespace soro {

// Where a piece of a scene came from: file and 1-based line and column. Lines of 0 mean
// "not from a file" (command-line overrides, components made in C++).
struct SourceLocation {
    std::string file;
    int line = 0;
    int column = 0;

    // "file:line:col", "file" or "<command line>" as compilers print it.
    std::string str() const;
    // A file path written here (an attribute's value): a relative one is relative to the directory
    // of this file when the location is in a file (line > 0), else (the command line) as given.
    std::string resolvePath(const std::string& path) const;
};

}  // namespace soro
