#pragma once
// Binary scalars of the mesh formats (internal header): the one byte-swap helper and the decoding
// of arrays of VTK scalar types into double or integer vectors.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string_view>
#include <type_traits>
#include <vector>

namespace soro::mesh::detail {

// True on a little-endian host (compared with each file's byte order).
inline bool hostIsLittleEndian() {
    const std::uint16_t one = 1;
    unsigned char first = 0;
    std::memcpy(&first, &one, 1);
    return first == 1;
}

// Loads one T from unaligned bytes, reversing the byte order if `swap`.
template <class T>
T loadScalar(const char* bytes, bool swap) {
    static_assert(std::is_arithmetic_v<T>);
    char buffer[sizeof(T)];
    std::memcpy(buffer, bytes, sizeof(T));
    if (swap)
        for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(buffer[i], buffer[sizeof(T) - 1 - i]);
    T value;
    std::memcpy(&value, buffer, sizeof(T));
    return value;
}

enum class ScalarType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64 };

std::size_t sizeOf(ScalarType type);
bool isFloating(ScalarType type);
// VTK XML names: "Float32", "Int64", "UInt8", ...
std::optional<ScalarType> scalarTypeFromXmlName(std::string_view name);
// VTK legacy names: "float", "double", "int", "vtktypeint64", "unsigned_char", ...
std::optional<ScalarType> scalarTypeFromLegacyName(std::string_view name);

// Decodes bytes.size() / sizeOf(type) values (the caller checks the size is a multiple).
void decodeScalars(std::string_view bytes, ScalarType type, bool swap, std::vector<double>& out);
void decodeScalars(std::string_view bytes, ScalarType type, bool swap, std::vector<long long>& out);

}  // namespace soro::mesh::detail
