#include "io/OutputFiles.h"

#include "core/Component.h"
#include "core/Sample.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace soro {

std::filesystem::path resolveOutputPath(const RunContext& context, const std::string& filename) {
    std::filesystem::path path = filename;
    if (path.is_relative()) path = std::filesystem::path(context.outputDirectory) / path;
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    return path;
}

void appendNumber(std::string& text, double v, char separator) {
    char number[32];
    std::snprintf(number, sizeof number, "%.17g", v);
    if (separator != '\0') text += separator;
    text += number;
}

OutputFile::OutputFile(const Component& owner, const std::filesystem::path& path) : owner_(owner), path_(path) {
    file_ = std::fopen(path.string().c_str(), "w");
    if (!file_) throw std::runtime_error(owner.describe() + ": cannot write '" + path.string() + "': " + std::strerror(errno));
}

OutputFile::~OutputFile() {
    if (file_) std::fclose(file_);
}

void OutputFile::write(const std::string& text) {
    if (!file_) throw std::runtime_error(owner_.describe() + ": '" + path_.string() + "' is already closed");
    if (std::fwrite(text.data(), 1, text.size(), file_) != text.size() || std::fflush(file_) != 0)
        throw std::runtime_error(owner_.describe() + ": write error on '" + path_.string() + "': " + std::strerror(errno));
}

void OutputFile::close() {
    if (!file_) return;
    std::FILE* file = file_;
    file_ = nullptr;
    if (std::fclose(file) != 0) throw std::runtime_error(owner_.describe() + ": error closing '" + path_.string() + "'");
}

void writeFileAtomically(const Component& owner, const std::filesystem::path& path, const std::string& text) {
    std::filesystem::path temporary = path;
    temporary += ".tmp";
    {
        OutputFile file(owner, temporary);
        file.write(text);
        file.close();
    }
    std::error_code error;
    std::filesystem::rename(temporary, path, error);
    if (error)
        throw std::runtime_error(owner.describe() + ": cannot rename '" + temporary.string() + "' to '" + path.string() +
                                 "': " + error.message());
}

}  // namespace soro
