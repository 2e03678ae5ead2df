#include "mesh/Scalars.h"

#include "mesh/Cursor.h"

#include <string>

namespace soro::mesh::detail {

std::size_t sizeOf(ScalarType type) {
    switch (type) {
    case ScalarType::Int8:
    case ScalarType::UInt8:
        return 1;
    case ScalarType::Int16:
    case ScalarType::UInt16:
        return 2;
    case ScalarType::Int32:
    case ScalarType::UInt32:
    case ScalarType::Float32:
        return 4;
    case ScalarType::Int64:
    case ScalarType::UInt64:
    case ScalarType::Float64:
        return 8;
    }
    return 1;
}

bool isFloating(ScalarType type) {
    return type == ScalarType::Float32 || type == ScalarType::Float64;
}

std::optional<ScalarType> scalarTypeFromXmlName(std::string_view name) {
    static const std::pair<const char*, ScalarType> table[] = {
        {"Int8", ScalarType::Int8},       {"UInt8", ScalarType::UInt8},   {"Int16", ScalarType::Int16},
        {"UInt16", ScalarType::UInt16},   {"Int32", ScalarType::Int32},   {"UInt32", ScalarType::UInt32},
        {"Int64", ScalarType::Int64},     {"UInt64", ScalarType::UInt64}, {"Float32", ScalarType::Float32},
        {"Float64", ScalarType::Float64},
    };
    for (const auto& [n, t] : table)
        if (equalsIgnoreCase(name, n)) return t;
    return std::nullopt;
}

std::optional<ScalarType> scalarTypeFromLegacyName(std::string_view name) {
    // VTK legacy writers use C names (long is 64-bit in the VTK 5.1 format) or vtktype* names
    static const std::pair<const char*, ScalarType> table[] = {
        {"char", ScalarType::Int8},
        {"unsigned_char", ScalarType::UInt8},
        {"short", ScalarType::Int16},
        {"unsigned_short", ScalarType::UInt16},
        {"int", ScalarType::Int32},
        {"unsigned_int", ScalarType::UInt32},
        {"long", ScalarType::Int64},
        {"unsigned_long", ScalarType::UInt64},
        {"vtkIdType", ScalarType::Int64},
        {"float", ScalarType::Float32},
        {"double", ScalarType::Float64},
        {"vtktypeint8", ScalarType::Int8},
        {"vtktypeuint8", ScalarType::UInt8},
        {"vtktypeint16", ScalarType::Int16},
        {"vtktypeuint16", ScalarType::UInt16},
        {"vtktypeint32", ScalarType::Int32},
        {"vtktypeuint32", ScalarType::UInt32},
        {"vtktypeint64", ScalarType::Int64},
        {"vtktypeuint64", ScalarType::UInt64},
        {"vtktypefloat32", ScalarType::Float32},
        {"vtktypefloat64", ScalarType::Float64},
    };
    for (const auto& [n, t] : table)
        if (equalsIgnoreCase(name, n)) return t;
    return std::nullopt;
}

namespace {

// Converts each element of one scalar type into Out
template <class Out, class In>
void decodeAs(std::string_view bytes, bool swap, std::vector<Out>& out) {
    const std::size_t n = bytes.size() / sizeof(In);
    out.reserve(out.size() + n);
    for (std::size_t i = 0; i < n; ++i)
        out.push_back(static_cast<Out>(loadScalar<In>(bytes.data() + i * sizeof(In), swap)));
}

template <class Out>
void decodeAny(std::string_view bytes, ScalarType type, bool swap, std::vector<Out>& out) {
    switch (type) {
    case ScalarType::Int8:
        return decodeAs<Out, std::int8_t>(bytes, swap, out);
    case ScalarType::UInt8:
        return decodeAs<Out, std::uint8_t>(bytes, swap, out);
    case ScalarType::Int16:
        return decodeAs<Out, std::int16_t>(bytes, swap, out);
    case ScalarType::UInt16:
        return decodeAs<Out, std::uint16_t>(bytes, swap, out);
    case ScalarType::Int32:
        return decodeAs<Out, std::int32_t>(bytes, swap, out);
    case ScalarType::UInt32:
        return decodeAs<Out, std::uint32_t>(bytes, swap, out);
    case ScalarType::Int64:
        return decodeAs<Out, std::int64_t>(bytes, swap, out);
    case ScalarType::UInt64:
        return decodeAs<Out, std::uint64_t>(bytes, swap, out);
    case ScalarType::Float32:
        return decodeAs<Out, float>(bytes, swap, out);
    case ScalarType::Float64:
        return decodeAs<Out, double>(bytes, swap, out);
    }
}

}  // namespace

void decodeScalars(std::string_view bytes, ScalarType type, bool swap, std::vector<double>& out) {
    decodeAny(bytes, type, swap, out);
}

void decodeScalars(std::string_view bytes, ScalarType type, bool swap, std::vector<long long>& out) {
    // Callers reject floating types for index arrays before decoding them
    decodeAny(bytes, type, swap, out);
}

}  // namespace soro::mesh::detail
