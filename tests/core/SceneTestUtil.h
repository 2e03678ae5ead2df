#pragma once
// Helpers shared by the scene tests: load inline XML, expect a diagnostic at a position.
#include "core/Scene.h"
#include "core/Version.h"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

namespace soro::test {

// Wraps component elements in a root node; the first line of `body` is line 2 of the file.
// Column of `token` on `line` (1-based), for lines of inline scenes.
// The names of the tests of one GoogleTest suite in this executable, in declaration order (for
// tests that check a document lists every test).
inline std::vector<std::string> testNamesOfSuite(const std::string& suiteName) {
    std::vector<std::string> names;
    const auto* unit = ::testing::UnitTest::GetInstance();
    for (int i = 0; i < unit->total_test_suite_count(); ++i) {
        const auto* suite = unit->GetTestSuite(i);
        if (suite->name() != suiteName) continue;
        for (int j = 0; j < suite->total_test_count(); ++j) names.push_back(suite->GetTestInfo(j)->name());
    }
    return names;
}

inline int col(const std::string& line, const std::string& token) {
    size_t at = line.find(token);
    EXPECT_NE(at, std::string::npos) << token;
    return static_cast<int>(at) + 1;
}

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

// 1-based line and column of the first occurrence of `token` in `text`.
inline std::pair<int, int> lineColumn(const std::string& text, const std::string& token) {
    size_t at = text.find(token);
    EXPECT_NE(at, std::string::npos) << token;
    if (at == std::string::npos) return {0, 0};
    size_t lineStart = text.rfind('\n', at);
    lineStart = lineStart == std::string::npos ? 0 : lineStart + 1;
    int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
    return {line, static_cast<int>(at - lineStart) + 1};
}

// Loads `xml` and expects the first diagnostic at the first occurrence of `token` (usually an
// attribute, e.g. "mass="), containing `fragment`.
inline void expectSceneErrorAt(const std::string& xml, const std::string& token, const std::string& fragment) {
    const auto [line, column] = lineColumn(xml, token);
    expectSceneError(xml, line, column, fragment);
}

// The soro command of this build with `arguments`: its exit code and its stdout and stderr.
struct CommandResult {
    int exitCode;
    std::string output;
};
inline CommandResult runSoro(const std::string& arguments) {
    const std::string command = std::string(SORO_BINARY_DIR) + "/bin/soro " + arguments + " 2>&1";
    FILE* pipe = popen(command.c_str(), "r");
    std::string output;
    char buffer[4096];
    while (size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
    const int status = pclose(pipe);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

// A fresh, empty directory under the build tree, of this test process: ctest -j runs every test
// in its own process, and two of them must not empty each other's directory.
// Directories of test processes that have ended are removed on the way.
inline std::filesystem::path freshDirectory(const std::string& name) {
    const std::filesystem::path root = std::filesystem::path(SORO_BINARY_DIR) / "test-output";
    static const bool swept = [&root] {
        std::error_code ignored;
        for (const auto& entry : std::filesystem::directory_iterator(root, ignored)) {
            const std::string leaf = entry.path().filename().string();
            if (leaf.rfind("pid-", 0) != 0) continue;
            const int pid = std::atoi(leaf.c_str() + 4);
            if (pid > 0 && pid != ::getpid() && ::kill(pid, 0) != 0 && errno == ESRCH) std::filesystem::remove_all(entry.path(), ignored);
        }
        return true;
    }();
    (void)swept;
    std::filesystem::path dir = root / ("pid-" + std::to_string(::getpid())) / name;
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

// The reference data outside the repository (../shared/data) that a scene or a file it includes
// (<Include file="...">) reads, if it is missing: such scenes are skipped, as the tests of that
// data are.
inline std::optional<std::filesystem::path> missingSharedData(const std::filesystem::path& scene) {
    std::ifstream in(scene);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (const std::string key : {" filename=\"", " file=\""}) {
        for (size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + 1)) {
            const size_t begin = at + key.size(), end = text.find('"', begin);
            const std::string file = text.substr(begin, end - begin);
            const std::filesystem::path resolved = scene.parent_path() / file;
            if (key == " file=\"") {
                if (resolved.extension() != ".xml" || !std::filesystem::exists(resolved)) continue;
                if (auto missing = missingSharedData(resolved)) return missing;
            } else if (file.find("shared/data/") != std::string::npos && !std::filesystem::exists(resolved)) {
                return resolved;
            }
        }
    }
    return std::nullopt;
}

}  // namespace soro::test
