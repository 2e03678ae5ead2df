#include "mesh/VtkXmlReader.h"

#include "mesh/Cursor.h"
#include "mesh/VtkCells.h"

#include <zlib.h>
#include <pugixml.hpp>

#include <algorithm>
#include <cstdint>

namespace soro::mesh::detail {

namespace {

// 1-based line of a byte offset of the XML text
int lineAt(std::string_view xml, std::ptrdiff_t offset) {
    const auto at = std::min<std::size_t>(static_cast<std::size_t>(std::max<std::ptrdiff_t>(offset, 0)), xml.size());
    return 1 + static_cast<int>(std::count(xml.begin(), xml.begin() + at, '\n'));
}

// File-wide settings of the VTKFile element and the appended data block
struct XmlFile {
    XmlFile(const std::string& path_, std::string_view xml_) : path(path_), xml(xml_) {}
    const std::string& path;
    std::string_view xml;  // the text given to pugixml (offsets of its nodes index into it)
    bool swap = false;     // file byte order differs from the host's
    int headerBytes = 4;   // UInt32 or UInt64 size headers
    bool zlib = false;
    std::string_view appended;  // AppendedData after the '_' marker
    bool appendedBase64 = false;
    std::string appendedDecoded;          // base64 AppendedData decoded once
    std::vector<std::size_t> quadToByte;  // byte offset of each base64 quad of appendedDecoded

    // Line number of an XML node, for messages
    int lineOf(const pugi::xml_node& node) const { return lineAt(xml, node.offset_debug()); }
    [[noreturn]] void failAt(const pugi::xml_node& node, const std::string& message) const {
        throw MeshError(path + ":" + std::to_string(lineOf(node)) + ": " + message);
    }
};

// Decodes base64 quad by quad, so that separately encoded blocks (a header, then the data, each
// with its own '=' padding) decode as one byte stream. Whitespace is ignored. If `quadToByte` is
// given, it receives the output size at the start of every quad.
bool decodeBase64(std::string_view text, std::string& out, std::vector<std::size_t>* quadToByte = nullptr) {
    auto value = [](char c) -> int {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        if (c == '+') return 62;
        if (c == '/') return 63;
        return -1;
    };
    out.reserve(out.size() + text.size() / 4 * 3);
    int quad[4];
    int filled = 0, padding = 0;
    for (char c : text) {
        if (c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
        if (filled == 0 && quadToByte) quadToByte->push_back(out.size());
        if (c == '=') {
            if (filled < 2) return false;
            quad[filled++] = 0;
            ++padding;
        } else {
            if (padding > 0 || (quad[filled] = value(c)) < 0) return false;
            ++filled;
        }
        if (filled == 4) {
            // 4 characters -> 3 bytes, fewer when padded
            const std::uint32_t bits = (quad[0] << 18) | (quad[1] << 12) | (quad[2] << 6) | quad[3];
            const char bytes[3] = {char(bits >> 16), char(bits >> 8), char(bits)};
            out.append(bytes, 3 - padding);
            filled = padding = 0;
        }
    }
    return filled == 0;
}

// Reads one size header value of the file's width and byte order
std::uint64_t readHeader(Cursor& c, const XmlFile& file, const char* what) {
    return file.headerBytes == 8 ? c.binary<std::uint64_t>(file.swap, what) : c.binary<std::uint32_t>(file.swap, what);
}

// One binary block: "size header + data", or with zlib "nblocks blocksize lastsize csize_1..n"
// followed by the compressed blocks. Returns the raw data bytes.
std::string unpackBlock(std::string_view block, const XmlFile& file, const char* what) {
    Cursor c(block, file.path);
    if (!file.zlib) {
        const std::uint64_t n = readHeader(c, file, what);
        if (n > c.remaining())
            c.fail(std::string(what) + ": the block announces " + std::to_string(n) + " bytes but only " +
                   std::to_string(c.remaining()) + " remain");
        return std::string(c.bytes(n, what));
    }
    // Compression header, checked against the bytes present before anything is allocated
    const std::uint64_t numBlocks = readHeader(c, file, what);
    const std::uint64_t blockSize = readHeader(c, file, what);
    const std::uint64_t lastSize = readHeader(c, file, what);
    c.count(static_cast<long long>(std::min<std::uint64_t>(numBlocks, 1ULL << 62)), file.headerBytes,
            "compressed blocks");
    std::vector<std::uint64_t> compressed(numBlocks);
    std::uint64_t totalCompressed = 0;
    for (auto& size : compressed) totalCompressed += size = readHeader(c, file, what);
    if (totalCompressed > c.remaining())
        c.fail(std::string(what) + ": the compressed blocks need " + std::to_string(totalCompressed) +
               " bytes but only " + std::to_string(c.remaining()) + " remain");
    const std::uint64_t last = lastSize == 0 ? blockSize : lastSize;
    const std::uint64_t rawSize = numBlocks == 0 ? 0 : (numBlocks - 1) * blockSize + last;
    // zlib cannot expand data by more than about 1032:1
    if (blockSize > (1ULL << 40) || rawSize > 1100 * totalCompressed + 1024)
        c.fail(std::string(what) + ": implausible uncompressed size " + std::to_string(rawSize));
    // Inflate block by block into the output
    std::string raw(rawSize, '\0');
    std::size_t at = 0;
    for (std::uint64_t b = 0; b < numBlocks; ++b) {
        std::string_view in = c.bytes(compressed[b], what);
        uLongf outSize = static_cast<uLongf>(b + 1 == numBlocks ? last : blockSize);
        const uLongf expected = outSize;
        const int status = uncompress(reinterpret_cast<Bytef*>(&raw[at]), &outSize,
                                      reinterpret_cast<const Bytef*>(in.data()), static_cast<uLong>(in.size()));
        if (status != Z_OK || outSize != expected)
            c.fail(std::string(what) + ": zlib block " + std::to_string(b) + " is corrupt (" + zError(status) + ")");
        at += outSize;
    }
    return raw;
}

// The values of one DataArray as doubles or integers, whatever its format and type
template <class T>
std::vector<T> readDataArray(XmlFile& file, const pugi::xml_node& array, const char* name) {
    const std::string typeName = array.attribute("type").as_string();
    const std::optional<ScalarType> type = scalarTypeFromXmlName(typeName);
    if (!type) file.failAt(array, std::string("DataArray '") + name + "': unsupported type '" + typeName + "'");
    if (std::is_integral_v<T> && isFloating(*type))
        file.failAt(array, std::string("DataArray '") + name + "' must have an integer type, not " + typeName);
    const std::string format = array.attribute("format").as_string("ascii");
    const std::string what = std::string("DataArray '") + name + "'";
    std::vector<T> values;

    if (format == "ascii") {
        // Whitespace-separated numbers, with line numbers from the XML
        const pugi::xml_node text = array.first_child();
        const std::string_view body = text.value();
        Cursor c(body, file.path, text ? file.lineOf(text) : file.lineOf(array));
        while (c.skipSpace()) {
            if constexpr (std::is_floating_point_v<T>)
                values.push_back(c.real(what.c_str()));
            else
                values.push_back(c.integer(what.c_str()));
        }
        return values;
    }

    // Binary data: inline base64, or a block of the appended data at `offset`
    std::string raw;
    if (format == "binary") {
        std::string bytes;
        if (!decodeBase64(array.child_value(), bytes)) file.failAt(array, what + ": invalid base64 data");
        raw = unpackBlock(bytes, file, what.c_str());
    } else if (format == "appended") {
        if (file.appended.empty() && file.appendedDecoded.empty())
            file.failAt(array, what + ": format=\"appended\" but the file has no AppendedData");
        const long long offset = array.attribute("offset").as_llong(-1);
        if (file.appendedBase64) {
            if (offset < 0 || offset % 4 != 0 || static_cast<std::size_t>(offset / 4) >= file.quadToByte.size())
                file.failAt(array, what + ": bad appended offset " + std::to_string(offset));
            raw = unpackBlock(std::string_view(file.appendedDecoded).substr(file.quadToByte[offset / 4]), file,
                              what.c_str());
        } else {
            if (offset < 0 || static_cast<std::size_t>(offset) >= file.appended.size())
                file.failAt(array, what + ": bad appended offset " + std::to_string(offset));
            raw = unpackBlock(file.appended.substr(offset), file, what.c_str());
        }
    } else {
        file.failAt(array, what + ": unsupported format '" + format + "'");
    }
    if (raw.size() % sizeOf(*type) != 0)
        file.failAt(array, what + ": " + std::to_string(raw.size()) + " bytes is not a whole number of " + typeName);
    decodeScalars(raw, *type, file.swap, values);
    return values;
}

// The DataArray of <holder><parentName> named `name` (the first one if `name` is null)
pugi::xml_node findArray(const XmlFile& file, const pugi::xml_node& holder, const char* parentName, const char* name) {
    const pugi::xml_node parent = holder.child(parentName);
    if (!parent) file.failAt(holder, std::string("<") + holder.name() + "> has no <" + parentName + ">");
    for (pugi::xml_node a : parent.children("DataArray"))
        if (!name || std::string_view(a.attribute("Name").as_string()) == name) return a;
    file.failAt(parent, std::string("<") + parent.name() + "> has no DataArray" +
                            (name ? std::string(" Name=\"") + name + "\"" : ""));
}

// "vtu-ascii", "vtu-base64", "vtu-appended-raw", ... from the points array, plus "-zlib"
std::string formatName(const XmlFile& file, const pugi::xml_node& points) {
    const std::string format = points.attribute("format").as_string("ascii");
    if (format == "ascii") return "vtu-ascii";
    std::string name = format == "binary"    ? "vtu-base64"
                       : file.appendedBase64 ? "vtu-appended-base64"
                                             : "vtu-appended-raw";
    return file.zlib ? name + "-zlib" : name;
}

}  // namespace

VolumeMesh readVtkXml(std::string_view content, const std::string& path) {
    // Raw appended data is not XML: parse only the text up to it, closing the open elements
    std::string xml(content);
    std::string_view appended;
    const std::size_t appendedTag = content.find("<AppendedData");
    if (appendedTag != std::string_view::npos) {
        const std::size_t tagEnd = content.find('>', appendedTag);
        const std::size_t marker = tagEnd == std::string_view::npos ? tagEnd : content.find('_', tagEnd);
        if (marker == std::string_view::npos) fail(path, "<AppendedData> without its '_' marker");
        std::size_t end = content.rfind("</AppendedData>");
        if (end == std::string_view::npos || end < marker) end = content.size();
        appended = content.substr(marker + 1, end - marker - 1);
        xml = std::string(content.substr(0, tagEnd + 1)) + "</AppendedData></VTKFile>";
    }

    // Parse the XML
    pugi::xml_document doc;
    const pugi::xml_parse_result parsed = doc.load_buffer(xml.data(), xml.size());
    if (!parsed) {
        throw MeshError(path + ":" + std::to_string(lineAt(xml, parsed.offset)) +
                        ": XML error: " + parsed.description());
    }
    XmlFile file(path, xml);
    const pugi::xml_node root = doc.child("VTKFile");
    if (!root) fail(path, "no <VTKFile> element");
    const std::string type = root.attribute("type").as_string();
    if (type != "UnstructuredGrid")
        file.failAt(root, "VTK XML type '" + type + "' is not supported (expected UnstructuredGrid)");

    // File-wide attributes: byte order, header type, compressor, appended encoding
    const std::string byteOrder = root.attribute("byte_order").as_string("LittleEndian");
    if (byteOrder != "LittleEndian" && byteOrder != "BigEndian")
        file.failAt(root, "unknown byte_order '" + byteOrder + "'");
    file.swap = (byteOrder == "LittleEndian") != hostIsLittleEndian();
    const std::string headerType = root.attribute("header_type").as_string("UInt32");
    if (headerType != "UInt32" && headerType != "UInt64")
        file.failAt(root, "unsupported header_type '" + headerType + "'");
    file.headerBytes = headerType == "UInt64" ? 8 : 4;
    const std::string compressor = root.attribute("compressor").as_string();
    if (!compressor.empty() && compressor != "vtkZLibDataCompressor")
        file.failAt(root, "compressor '" + compressor + "' is not supported (only vtkZLibDataCompressor)");
    file.zlib = !compressor.empty();
    if (const pugi::xml_node data = root.child("AppendedData")) {
        const std::string encoding = data.attribute("encoding").as_string("raw");
        if (encoding != "raw" && encoding != "base64")
            file.failAt(data, "unknown AppendedData encoding '" + encoding + "'");
        file.appendedBase64 = encoding == "base64";
        if (file.appendedBase64 && !decodeBase64(appended, file.appendedDecoded, &file.quadToByte))
            file.failAt(data, "invalid base64 in AppendedData");
        file.appended = appended;
    }

    const pugi::xml_node grid = root.child("UnstructuredGrid");
    if (!grid || !grid.child("Piece")) file.failAt(root, "no <UnstructuredGrid><Piece>");
    MeshBuilder builder(path, formatName(file, findArray(file, grid.child("Piece"), "Points", nullptr)));
    VolumeMesh& mesh = builder.mesh();

    for (pugi::xml_node piece : grid.children("Piece")) {
        // Points: 3 coordinates per point
        const long long numPoints = piece.attribute("NumberOfPoints").as_llong(-1);
        const long long numCells = piece.attribute("NumberOfCells").as_llong(-1);
        if (numPoints < 0 || numCells < 0) file.failAt(piece, "<Piece> needs NumberOfPoints and NumberOfCells");
        const pugi::xml_node pointsArray = findArray(file, piece, "Points", nullptr);
        const std::vector<double> xyz = readDataArray<double>(file, pointsArray, "Points");
        if (xyz.size() != 3 * static_cast<unsigned long long>(numPoints))
            file.failAt(pointsArray, "Points holds " + std::to_string(xyz.size()) + " values, expected 3 x " +
                                         std::to_string(numPoints) + " (NumberOfPoints)");
        const std::size_t pointBase = mesh.points.size();
        for (std::size_t i = 0; i < xyz.size(); i += 3) mesh.points.emplace_back(xyz[i], xyz[i + 1], xyz[i + 2]);

        // Cells: connectivity, end offsets, types
        const pugi::xml_node cellsNode = piece.child("Cells");
        if (!cellsNode) {
            if (numCells > 0)
                file.failAt(piece, "<Piece> has NumberOfCells=" + std::to_string(numCells) + " but no <Cells>");
            continue;
        }
        VtkCellArrays cells;
        cells.connectivity =
            readDataArray<long long>(file, findArray(file, piece, "Cells", "connectivity"), "connectivity");
        const pugi::xml_node offsetsArray = findArray(file, piece, "Cells", "offsets");
        std::vector<long long> ends = readDataArray<long long>(file, offsetsArray, "offsets");
        const pugi::xml_node typesArray = findArray(file, piece, "Cells", "types");
        cells.types = readDataArray<long long>(file, typesArray, "types");
        if (ends.size() != static_cast<unsigned long long>(numCells) || cells.types.size() != ends.size())
            file.failAt(cellsNode, "NumberOfCells is " + std::to_string(numCells) + " but offsets has " +
                                       std::to_string(ends.size()) + " and types " +
                                       std::to_string(cells.types.size()) + " values");
        cells.offsets.reserve(ends.size() + 1);
        cells.offsets.push_back(0);
        cells.offsets.insert(cells.offsets.end(), ends.begin(), ends.end());
        addVtkCells(builder, cells, pointBase, static_cast<std::size_t>(numPoints));
    }
    return builder.finish();
}

}  // namespace soro::mesh::detail
