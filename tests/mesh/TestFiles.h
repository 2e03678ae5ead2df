#pragma once
// Temporary files for the mesh tests.
#include "MeshWriters.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace soro::mesh::testing {

// A fresh file path in this process's temporary directory, holding `bytes`
inline std::string tempFile(const std::string& name, const std::string& bytes) {
    const std::filesystem::path dir =
        std::filesystem::path(::testing::TempDir()) / ("soro_mesh_tests_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string path = (dir / name).string();
    writeFile(path, bytes);
    return path;
}

// Assertions on error messages (GoogleTest only, no gmock)
inline ::testing::AssertionResult hasSubstr(const std::string& text, const std::string& part) {
    if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}
inline ::testing::AssertionResult startsWith(const std::string& text, const std::string& prefix) {
    if (text.rfind(prefix, 0) == 0) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "'" << text << "' does not start with '" << prefix << "'";
}

}  // namespace soro::mesh::testing
