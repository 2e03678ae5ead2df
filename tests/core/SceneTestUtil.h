#pragma once
// Helpers shared by the scene tests: load inline XML, expect a diagnostic at a position.
#include "core/Scene.h"
#include "core/Version.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace soro::test {

// Wraps component elements in a root node; the first line of `body` is line 2 of the file.
inline std::string sceneXml(const std::string& body) { return "<Node name=\"root\" dt=\"0.01\">\n" + body + "</Node>\n"; }

// Loads the text and expects the first diagnostic at (line, column) containing `fragment`.
inline void expectSceneError(const std::string& xml, int line, int column, const std::string& fragment,
                             const std::string& file = "bad.xml") {
    try {
        Scene::loadText(xml, file);
        ADD_FAILURE() << "expected an error containing: " << fragment;
    } catch (const SceneError& e) {
        ASSERT_FALSE(e.diagnostics().empty());
        const Diagnostic& d = e.diagnostics().front();
        EXPECT_EQ(d.location.file, file) << e.what();
        EXPECT_EQ(d.location.line, line) << e.what();
        EXPECT_EQ(d.location.column, column) << e.what();
        EXPECT_NE(d.message.find(fragment), std::string::npos) << "message: " << d.message << "\nexpected: " << fragment;
    }
}

// A fresh, empty directory under the build tree.
inline std::filesystem::path freshDirectory(const std::string& name) {
    std::filesystem::path dir = std::filesystem::path(SORO_BINARY_DIR) / "test-output" / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

inline void writeFile(const std::filesystem::path& path, const std::string& text) {
    std::ofstream out(path);
    out << text;
}

inline std::string readFile(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline std::string scenePath(const std::string& name) { return std::string(SORO_SOURCE_DIR) + "/scenes/" + name; }

}  // namespace soro::test
