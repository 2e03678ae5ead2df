#include "mesh/VtkLegacyReader.h"

#include "mesh/Cursor.h"
#include "mesh/VtkCells.h"

#include <optional>

namespace soro::mesh::detail {

namespace {

struct LegacyInput {
    Cursor cursor;
    bool binary = false;  // BINARY files hold big-endian data right after each header line
};

// Reads n values of one type, as ASCII numbers or as a big-endian binary block
template <class T>
std::vector<T> readValues(LegacyInput& in, long long count, ScalarType type, const char* what) {
    Cursor& c = in.cursor;
    const std::size_t n = c.count(count, in.binary ? sizeOf(type) : 2, what);
    std::vector<T> values;
    if (in.binary) {
        c.skipLine();
        decodeScalars(c.bytes(n * sizeOf(type), what), type, hostIsLittleEndian(), values);
        return values;
    }
    values.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        if constexpr (std::is_floating_point_v<T>)
            values.push_back(c.real(what));
        else
            values.push_back(c.integer(what));
    }
    return values;
}

// The scalar type named after a section keyword, e.g. "POINTS 8 float"
ScalarType readType(Cursor& c, const char* what, bool integral) {
    std::string_view name = c.token(what);
    std::optional<ScalarType> type = scalarTypeFromLegacyName(name);
    if (!type || isFloating(*type) == integral)
        c.fail(std::string("unsupported data type '") + std::string(name) + "' in " + what);
    return *type;
}

// The next token without consuming it ("" at the end)
std::string_view peekToken(const Cursor& c) {
    Cursor copy = c;
    return copy.skipSpace() ? copy.token("") : std::string_view();
}

// The cells after "CELLS a b" (or POLYGONS, LINES, ...): the classic layout "k i0 .. ik-1" with
// a = number of cells and b = list size, or the VTK 5.1 layout with a = number of offsets and
// b = connectivity size followed by "OFFSETS type" and "CONNECTIVITY type" blocks
VtkCellArrays readCellBlock(LegacyInput& in, const char* section) {
    Cursor& c = in.cursor;
    const long long a = c.integer(section), b = c.integer(section);
    VtkCellArrays cells;
    Cursor afterHeader = c;
    afterHeader.skipLine();
    if (equalsIgnoreCase(peekToken(afterHeader), "OFFSETS")) {
        c.expect("OFFSETS", section);
        cells.offsets = readValues<long long>(in, a, readType(c, "OFFSETS", true), "OFFSETS");
        c.expect("CONNECTIVITY", section);
        cells.connectivity = readValues<long long>(in, b, readType(c, "CONNECTIVITY", true), "CONNECTIVITY");
        if (cells.offsets.empty()) cells.offsets.push_back(0);
    } else {
        const std::size_t numCells = c.count(a, 2, section);
        std::vector<long long> list = readValues<long long>(in, b, ScalarType::Int32, section);
        splitCountPrefixed(list, numCells, cells, c.path(), section);
    }
    return cells;
}

// POLYDATA sections carry no cell types: derive them from the section and the node count
void assignPolyDataTypes(VtkCellArrays& cells, std::string_view section) {
    const std::size_t n = cells.offsets.size() - 1;
    cells.types.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const long long k = cells.offsets[i + 1] - cells.offsets[i];
        if (equalsIgnoreCase(section, "POLYGONS"))
            cells.types[i] = k == 3 ? vtkTriangle : 7;
        else if (equalsIgnoreCase(section, "LINES"))
            cells.types[i] = k == 2 ? 3 : 4;
        else if (equalsIgnoreCase(section, "VERTICES"))
            cells.types[i] = k == 1 ? 1 : 2;
        else
            cells.types[i] = 6;  // TRIANGLE_STRIPS
    }
}

}  // namespace

VolumeMesh readVtkLegacy(std::string_view content, const std::string& path) {
    LegacyInput in{Cursor(content, path)};
    Cursor& c = in.cursor;

    // Header: version line, title line, ASCII|BINARY, DATASET <type>
    c.skipLine();
    c.skipLine();
    std::string_view encoding = c.token("the header");
    if (equalsIgnoreCase(encoding, "BINARY"))
        in.binary = true;
    else if (!equalsIgnoreCase(encoding, "ASCII"))
        c.fail("expected ASCII or BINARY, got '" + std::string(encoding) + "'");
    c.expect("DATASET", "the header");
    std::string_view dataset = c.token("the header");
    const bool polyData = equalsIgnoreCase(dataset, "POLYDATA");
    if (!polyData && !equalsIgnoreCase(dataset, "UNSTRUCTURED_GRID"))
        c.fail("DATASET " + std::string(dataset) + " is not supported (expected UNSTRUCTURED_GRID or POLYDATA)");

    MeshBuilder builder(path, in.binary ? "vtk-legacy-binary" : "vtk-legacy-ascii");
    VolumeMesh& mesh = builder.mesh();
    std::vector<VtkCellArrays> blocks;  // cell sections in file order
    std::optional<std::vector<long long>> cellTypes;
    bool havePoints = false;

    // Geometry sections until the attribute data (or the end of the file)
    while (c.skipSpace()) {
        std::string_view keyword = c.token("the dataset");
        if (equalsIgnoreCase(keyword, "POINTS")) {
            // POINTS n float|double, then 3n coordinates
            const auto n = static_cast<long long>(c.count(c.integer("POINTS"), 6, "points"));
            const ScalarType type = readType(c, "POINTS", false);
            std::vector<double> xyz = readValues<double>(in, 3 * n, type, "POINTS");
            mesh.points.reserve(n);
            for (long long i = 0; i < n; ++i) mesh.points.emplace_back(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
            havePoints = true;
        } else if (!polyData && equalsIgnoreCase(keyword, "CELLS")) {
            blocks.push_back(readCellBlock(in, "CELLS"));
        } else if (!polyData && equalsIgnoreCase(keyword, "CELL_TYPES")) {
            const long long n = c.integer("CELL_TYPES");
            cellTypes = readValues<long long>(in, n, ScalarType::Int32, "CELL_TYPES");
        } else if (polyData &&
                   (equalsIgnoreCase(keyword, "POLYGONS") || equalsIgnoreCase(keyword, "LINES") ||
                    equalsIgnoreCase(keyword, "VERTICES") || equalsIgnoreCase(keyword, "TRIANGLE_STRIPS"))) {
            blocks.push_back(readCellBlock(in, std::string(keyword).c_str()));
            assignPolyDataTypes(blocks.back(), keyword);
        } else if (equalsIgnoreCase(keyword, "METADATA")) {
            // METADATA blocks (VTK 5.1 writers) end at an empty line
            c.skipLine();
            while (c.remaining() > 0) {
                Cursor line = c.restOfLine();
                if (!line.skipSpace()) break;
            }
        } else if (equalsIgnoreCase(keyword, "POINT_DATA") || equalsIgnoreCase(keyword, "CELL_DATA") ||
                   equalsIgnoreCase(keyword, "FIELD")) {
            break;
        } else {
            c.fail("unexpected keyword '" + std::string(keyword) + "' in DATASET " + std::string(dataset));
        }
    }

    // Cells refer to the points: check them once everything is read
    if (!havePoints) c.fail("no POINTS section");
    if (!polyData && !blocks.empty()) {
        if (blocks.size() > 1) c.fail("more than one CELLS section");
        if (!cellTypes) c.fail("CELLS without CELL_TYPES");
        blocks[0].types = std::move(*cellTypes);
    }
    for (const VtkCellArrays& cells : blocks) addVtkCells(builder, cells, 0, mesh.points.size());
    return builder.finish();
}

}  // namespace soro::mesh::detail
