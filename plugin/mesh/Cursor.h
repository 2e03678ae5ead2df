#pragma once
// A read position in the bytes of one mesh file, shared by every reader (internal header).
// It reads whitespace-separated ASCII tokens and numbers (counting lines for error messages) and
// raw binary values of either byte order from the same position, because Gmsh and VTK legacy
// files interleave ASCII keywords with binary blocks.
#include "mesh/MeshReader.h"
#include "mesh/Scalars.h"

#include <cstddef>
#include <string>
#include <string_view>

namespace soro::mesh::detail {

class Cursor {
public:
    // `text` and `path` must outlive the cursor; `firstLine` is the line number of text[0].
    Cursor(std::string_view text, const std::string& path, int firstLine = 1);

    // --- ASCII ---
    // Skips spaces, tabs and line ends; false at the end of the text.
    bool skipSpace();
    // The next token; throws "unexpected end of file in <what>" at the end.
    std::string_view token(const char* what);
    // The next token as a number; throws "expected a number in <what>, got '<token>'".
    double real(const char* what);
    long long integer(const char* what);
    // The rest of the current line (possibly empty) as a cursor of its own; moves past the line end.
    Cursor restOfLine();
    // Skips to just after the next line end (used before a binary block that follows a header line).
    void skipLine();
    // Throws unless the next token equals `keyword` (case-insensitive).
    void expect(std::string_view keyword, const char* what);
    // Moves to just after the next occurrence of `needle`; false (at the end) if there is none.
    bool skipPast(std::string_view needle);

    // --- binary ---
    // The next n raw bytes; throws "unexpected end of file in <what>".
    std::string_view bytes(std::size_t n, const char* what);
    // One binary value of type T (swapped if `swap`).
    template <class T>
    T binary(bool swap, const char* what) {
        return loadScalar<T>(bytes(sizeof(T), what).data(), swap);
    }

    // --- bookkeeping ---
    // Validates a count announced by a header before anything is reserved: each item needs at
    // least `minBytes` of the remaining file. Returns the count; throws if negative or too large.
    std::size_t count(long long n, std::size_t minBytes, const char* what) const;
    std::size_t remaining() const { return text_.size() - pos_; }
    int line() const { return line_; }
    const std::string& path() const { return *path_; }
    // Throws MeshError "<path>:<line>: <message>" (line omitted once binary data has been read).
    [[noreturn]] void fail(const std::string& message) const;

private:
    std::string_view text_;
    const std::string* path_;  // cheap copies: cursors are copied to peek ahead
    std::size_t pos_ = 0;
    int line_ = 1;  // 0 once binary bytes were consumed: line numbers are no longer meaningful
};

// Throws MeshError "<path>: <message>".
[[noreturn]] void fail(const std::string& path, const std::string& message);

// Case-insensitive ASCII comparison.
bool equalsIgnoreCase(std::string_view a, std::string_view b);

// Parses a whole token as a number (a leading '+' is accepted); false if it is not one.
bool parseReal(std::string_view token, double& value);
bool parseInteger(std::string_view token, long long& value);

}  // namespace soro::mesh::detail
