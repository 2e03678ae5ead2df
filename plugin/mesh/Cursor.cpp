#include "mesh/Cursor.h"

#include <cctype>
#include <charconv>
#include <cstring>

namespace soro::mesh::detail {

void fail(const std::string& path, const std::string& message) {
    throw MeshError(path + ": " + message);
}

bool equalsIgnoreCase(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i])))
            return false;
    return true;
}

bool parseReal(std::string_view token, double& value) {
    // from_chars rejects a leading '+', which C printf-style writers never emit but humans do
    if (token.size() > 1 && token[0] == '+' && token[1] != '-') token.remove_prefix(1);
    const char* end = token.data() + token.size();
    auto [ptr, ec] = std::from_chars(token.data(), end, value);
    return ec == std::errc() && ptr == end && !token.empty();
}

bool parseInteger(std::string_view token, long long& value) {
    if (token.size() > 1 && token[0] == '+' && token[1] != '-') token.remove_prefix(1);
    const char* end = token.data() + token.size();
    auto [ptr, ec] = std::from_chars(token.data(), end, value);
    return ec == std::errc() && ptr == end && !token.empty();
}

Cursor::Cursor(std::string_view text, const std::string& path, int firstLine)
    : text_(text), path_(&path), line_(firstLine) {}

void Cursor::fail(const std::string& message) const {
    if (line_ > 0) throw MeshError(*path_ + ":" + std::to_string(line_) + ": " + message);
    throw MeshError(*path_ + ": " + message);
}

bool Cursor::skipSpace() {
    // Count line ends while skipping so that errors can name the line of the next token
    while (pos_ < text_.size()) {
        char c = text_[pos_];
        if (c == '\n') {
            if (line_ > 0) ++line_;
        } else if (c != ' ' && c != '\t' && c != '\r' && c != '\f' && c != '\v') {
            return true;
        }
        ++pos_;
    }
    return false;
}

std::string_view Cursor::token(const char* what) {
    if (!skipSpace()) fail(std::string("unexpected end of file in ") + what + " (truncated file?)");
    // A token runs to the next whitespace character
    std::size_t start = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    return text_.substr(start, pos_ - start);
}

double Cursor::real(const char* what) {
    std::string_view t = token(what);
    double value = 0;
    if (!parseReal(t, value)) fail(std::string("expected a number in ") + what + ", got '" + std::string(t) + "'");
    return value;
}

long long Cursor::integer(const char* what) {
    std::string_view t = token(what);
    long long value = 0;
    if (!parseInteger(t, value)) fail(std::string("expected an integer in ") + what + ", got '" + std::string(t) + "'");
    return value;
}

Cursor Cursor::restOfLine() {
    // Skip blank characters but not the line end, so that an empty rest stays on this line
    std::size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    Cursor rest(text_.substr(pos_, end - pos_), *path_, line_);
    pos_ = end < text_.size() ? end + 1 : end;
    if (line_ > 0 && end < text_.size()) ++line_;
    return rest;
}

void Cursor::skipLine() {
    restOfLine();
}

void Cursor::expect(std::string_view keyword, const char* what) {
    std::string_view t = token(what);
    if (!equalsIgnoreCase(t, keyword))
        fail("expected '" + std::string(keyword) + "' in " + what + ", got '" + std::string(t) + "'");
}

bool Cursor::skipPast(std::string_view needle) {
    std::size_t found = text_.find(needle, pos_);
    std::size_t end = found == std::string_view::npos ? text_.size() : found + needle.size();
    // Keep the line count right when skipping ASCII text
    if (line_ > 0)
        for (std::size_t i = pos_; i < end; ++i) line_ += text_[i] == '\n';
    pos_ = end;
    return found != std::string_view::npos;
}

std::string_view Cursor::bytes(std::size_t n, const char* what) {
    line_ = 0;
    if (n > remaining()) fail(std::string("unexpected end of file in ") + what + " (truncated file?)");
    std::string_view out = text_.substr(pos_, n);
    pos_ += n;
    return out;
}

std::size_t Cursor::count(long long n, std::size_t minBytes, const char* what) const {
    if (n < 0) fail(std::string("negative count ") + std::to_string(n) + " of " + what);
    if (minBytes > 0 && static_cast<unsigned long long>(n) > remaining() / minBytes)
        fail("the file announces " + std::to_string(n) + " " + what + " but only " + std::to_string(remaining()) +
             " bytes remain (truncated file?)");
    return static_cast<std::size_t>(n);
}

}  // namespace soro::mesh::detail
