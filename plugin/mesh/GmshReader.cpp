#include "mesh/GmshReader.h"

#include "mesh/Cursor.h"
#include "mesh/MeshBuilder.h"

#include <cstdint>
#include <unordered_map>

namespace soro::mesh::detail {

namespace {

constexpr int gmshTriangle = 2;
constexpr int gmshTetrahedron = 4;

// Gmsh element types: node count (needed to walk binary element lists) and name
struct GmshType {
    int type;
    int nodes;
    const char* singular;
    const char* plural;
};
constexpr GmshType gmshTypes[] = {
    {1, 2, "line", "lines"},
    {2, 3, "triangle", "triangles"},
    {3, 4, "quadrangle", "quadrangles"},
    {4, 4, "tetrahedron", "tetrahedra"},
    {5, 8, "hexahedron", "hexahedra"},
    {6, 6, "prism", "prisms"},
    {7, 5, "pyramid", "pyramids"},
    {8, 3, "3-node line", "3-node lines"},
    {9, 6, "6-node triangle", "6-node triangles"},
    {10, 9, "9-node quadrangle", "9-node quadrangles"},
    {11, 10, "10-node tetrahedron", "10-node tetrahedra"},
    {12, 27, "27-node hexahedron", "27-node hexahedra"},
    {13, 18, "18-node prism", "18-node prisms"},
    {14, 14, "14-node pyramid", "14-node pyramids"},
    {15, 1, "point", "points"},
    {16, 8, "8-node quadrangle", "8-node quadrangles"},
    {17, 20, "20-node hexahedron", "20-node hexahedra"},
    {18, 15, "15-node prism", "15-node prisms"},
    {19, 13, "13-node pyramid", "13-node pyramids"},
    {20, 9, "9-node triangle", "9-node triangles"},
    {21, 10, "10-node triangle", "10-node triangles"},
    {22, 12, "12-node triangle", "12-node triangles"},
    {23, 15, "15-node triangle", "15-node triangles"},
    {24, 15, "15-node incomplete triangle", "15-node incomplete triangles"},
    {25, 21, "21-node triangle", "21-node triangles"},
    {26, 4, "4-node line", "4-node lines"},
    {27, 5, "5-node line", "5-node lines"},
    {28, 6, "6-node line", "6-node lines"},
    {29, 20, "20-node tetrahedron", "20-node tetrahedra"},
    {30, 35, "35-node tetrahedron", "35-node tetrahedra"},
    {31, 56, "56-node tetrahedron", "56-node tetrahedra"},
    {92, 64, "64-node hexahedron", "64-node hexahedra"},
    {93, 125, "125-node hexahedron", "125-node hexahedra"},
};

const GmshType* findType(long long type) {
    for (const GmshType& t : gmshTypes)
        if (t.type == type) return &t;
    return nullptr;
}

// The primitives of one encoding: ASCII tokens, or binary int / size_t / double of the file's
// byte order. Sections are parsed once against this interface for both encodings.
struct GmshInput {
    Cursor& c;
    bool binary = false;
    bool swap = false;
    int sizeBytes = 8;  // binary 4.1: width of size_t fields (the data-size of $MeshFormat)

    long long integer(const char* what) { return binary ? c.binary<std::int32_t>(swap, what) : c.integer(what); }
    long long size(const char* what) {
        if (!binary) return c.integer(what);
        if (sizeBytes == 4) return c.binary<std::uint32_t>(swap, what);
        return static_cast<long long>(c.binary<std::uint64_t>(swap, what));
    }
    double real(const char* what) { return binary ? c.binary<double>(swap, what) : c.real(what); }
    // The smallest number of bytes one item of `fields` numbers can take (for count checks)
    std::size_t minBytes(std::size_t binaryBytes, std::size_t fields) const {
        return binary ? binaryBytes : 2 * fields;
    }
};

// Node tags -> 0-based indices, and elements -> kept cells or dropped counts
class GmshMesh {
public:
    explicit GmshMesh(MeshBuilder& builder) : builder_(builder) {}

    void reserveNodes(std::size_t n) {
        builder_.mesh().points.reserve(builder_.mesh().points.size() + n);
        index_.reserve(index_.size() + n);
    }

    void addNode(long long tag, double x, double y, double z, const Cursor& where) {
        if (!index_.emplace(tag, static_cast<int>(builder_.mesh().points.size())).second)
            where.fail("node tag " + std::to_string(tag) + " appears twice in $Nodes");
        builder_.mesh().points.emplace_back(x, y, z);
    }

    // One element: kept if a tetrahedron or triangle (node count checked, tags mapped), else counted
    void addElement(long long tag, long long type, const std::vector<long long>& nodes, const Cursor& where) {
        const GmshType* info = findType(type);
        if (type != gmshTetrahedron && type != gmshTriangle) {
            if (info)
                builder_.drop({info->singular, info->plural});
            else
                builder_.drop(
                    {"element of Gmsh type " + std::to_string(type), "elements of Gmsh type " + std::to_string(type)});
            return;
        }
        const std::size_t expected = static_cast<std::size_t>(info->nodes);
        if (nodes.size() != expected)
            where.fail("element " + std::to_string(tag) + " (" + info->singular + "): expected " +
                       std::to_string(expected) + " node tags, got " + std::to_string(nodes.size()));
        std::array<int, 4> cell{};
        for (std::size_t k = 0; k < expected; ++k) {
            auto found = index_.find(nodes[k]);
            if (found == index_.end())
                where.fail("element " + std::to_string(tag) + " refers to node tag " + std::to_string(nodes[k]) +
                           ", which is not in $Nodes");
            cell[k] = found->second;
        }
        if (type == gmshTetrahedron)
            builder_.mesh().tetrahedra.push_back(cell);
        else
            builder_.mesh().triangles.push_back({cell[0], cell[1], cell[2]});
    }

private:
    MeshBuilder& builder_;
    std::unordered_map<long long, int> index_;
};

// ASCII: the first integer of an item, failing clearly when the section ends before all items
long long firstInteger(Cursor& c, const char* section, std::size_t found, std::size_t announced) {
    std::string_view t = c.token(section);
    if (!t.empty() && t[0] == '$')
        c.fail(std::string(section) + " announces " + std::to_string(announced) + " entries but ends after " +
               std::to_string(found));
    long long value = 0;
    if (!parseInteger(t, value))
        c.fail(std::string("expected an integer in ") + section + ", got '" + std::string(t) + "'");
    return value;
}

// ASCII: one element line "<tag> <fields...> <node tags...>" read as a cursor of its own
Cursor elementLine(GmshInput& in, std::size_t found, std::size_t announced) {
    Cursor probe = in.c;
    firstInteger(probe, "$Elements", found, announced);  // fails on a premature $EndElements
    in.c.skipSpace();
    return in.c.restOfLine();
}

// The node tags remaining on an ASCII element line
std::vector<long long> restAsIntegers(Cursor& line) {
    std::vector<long long> values;
    while (line.skipSpace()) values.push_back(line.integer("element node tags"));
    return values;
}

// Format 2.2 $Nodes: n, then n x "tag x y z" (binary: int32 tag, 3 doubles)
void readNodes22(GmshInput& in, GmshMesh& out) {
    const std::size_t n = in.c.count(in.c.integer("$Nodes"), in.minBytes(28, 4), "nodes");
    if (in.binary) in.c.skipLine();
    out.reserveNodes(n);
    for (std::size_t i = 0; i < n; ++i) {
        const long long tag = in.binary ? in.integer("$Nodes") : firstInteger(in.c, "$Nodes", i, n);
        const double x = in.real("$Nodes"), y = in.real("$Nodes"), z = in.real("$Nodes");
        out.addNode(tag, x, y, z, in.c);
    }
}

// Format 2.2 $Elements: n, then ASCII lines "tag type ntags tags... nodes..." or binary groups
// "type count ntags" followed by count x (tag, tags, nodes) as int32
void readElements22(GmshInput& in, GmshMesh& out) {
    const std::size_t n = in.c.count(in.c.integer("$Elements"), in.minBytes(12, 4), "elements");
    std::vector<long long> nodes;
    if (!in.binary) {
        for (std::size_t i = 0; i < n; ++i) {
            Cursor line = elementLine(in, i, n);
            const long long tag = line.integer("element"), type = line.integer("element");
            const long long numTags = line.integer("element");
            for (long long t = 0; t < numTags; ++t) line.integer("element tags");
            out.addElement(tag, type, restAsIntegers(line), line);
        }
        return;
    }
    in.c.skipLine();
    for (std::size_t done = 0; done < n;) {
        // One group header, then its elements
        const long long type = in.integer("$Elements"), count = in.integer("$Elements");
        const long long numTags = in.integer("$Elements");
        const GmshType* info = findType(type);
        if (!info) in.c.fail("element type " + std::to_string(type) + " is not supported in binary files");
        if (numTags < 0 || numTags > 1000) in.c.fail("bad number of element tags " + std::to_string(numTags));
        const std::size_t m = in.c.count(count, 4 * (1 + numTags + info->nodes), "elements");
        if (m == 0 || m > n - done) in.c.fail("element group of " + std::to_string(count) + " elements does not fit");
        for (std::size_t i = 0; i < m; ++i) {
            const long long tag = in.integer("$Elements");
            for (long long t = 0; t < numTags; ++t) in.integer("$Elements");
            nodes.resize(info->nodes);
            for (long long& node : nodes) node = in.integer("$Elements");
            out.addElement(tag, type, nodes, in.c);
        }
        done += m;
    }
}

// Format 4.1 $Nodes: "numBlocks numNodes minTag maxTag", then per entity block
// "dim entity parametric count", count tags, count x (x y z [u v w per dim if parametric])
void readNodes41(GmshInput& in, GmshMesh& out) {
    if (in.binary) in.c.skipLine();
    const long long numBlocks = in.size("$Nodes");
    const std::size_t numNodes = in.c.count(in.size("$Nodes"), in.minBytes(in.sizeBytes + 24, 4), "nodes");
    in.size("$Nodes");
    in.size("$Nodes");
    in.c.count(numBlocks, in.minBytes(12 + in.sizeBytes, 4), "node blocks");
    out.reserveNodes(numNodes);
    std::size_t total = 0;
    std::vector<long long> tags;
    for (long long b = 0; b < numBlocks; ++b) {
        const long long dim = in.integer("$Nodes");
        in.integer("$Nodes");
        const long long parametric = in.integer("$Nodes");
        const std::size_t count = in.c.count(in.size("$Nodes"), in.minBytes(in.sizeBytes + 24, 4), "nodes");
        if (count > numNodes - total)
            in.c.fail("$Nodes blocks hold more than the announced " + std::to_string(numNodes) + " nodes");
        const long long extra = parametric ? std::max(0LL, std::min(dim, 3LL)) : 0;
        // All tags of the block first, then all coordinates
        tags.resize(count);
        for (std::size_t i = 0; i < count; ++i)
            tags[i] = in.binary ? in.size("$Nodes") : firstInteger(in.c, "$Nodes", total + i, numNodes);
        for (std::size_t i = 0; i < count; ++i) {
            const double x = in.real("$Nodes"), y = in.real("$Nodes"), z = in.real("$Nodes");
            for (long long e = 0; e < extra; ++e) in.real("$Nodes");
            out.addNode(tags[i], x, y, z, in.c);
        }
        total += count;
    }
    if (total != numNodes)
        in.c.fail("$Nodes announces " + std::to_string(numNodes) + " nodes but its blocks hold " +
                  std::to_string(total));
}

// Format 4.1 $Elements: "numBlocks numElements minTag maxTag", then per entity block
// "dim entity type count" and count x "tag node tags..."
void readElements41(GmshInput& in, GmshMesh& out) {
    if (in.binary) in.c.skipLine();
    const long long numBlocks = in.size("$Elements");
    const std::size_t numElements = in.c.count(in.size("$Elements"), in.minBytes(2 * in.sizeBytes, 2), "elements");
    in.size("$Elements");
    in.size("$Elements");
    in.c.count(numBlocks, in.minBytes(12 + in.sizeBytes, 4), "element blocks");
    std::size_t total = 0;
    std::vector<long long> nodes;
    for (long long b = 0; b < numBlocks; ++b) {
        in.integer("$Elements");
        in.integer("$Elements");
        const long long type = in.integer("$Elements");
        const GmshType* info = findType(type);
        const std::size_t perElement = info ? 1 + info->nodes : 2;
        const std::size_t count =
            in.c.count(in.size("$Elements"), in.minBytes(in.sizeBytes * perElement, perElement), "elements");
        if (count > numElements - total)
            in.c.fail("$Elements blocks hold more than the announced " + std::to_string(numElements) + " elements");
        if (in.binary && !info) in.c.fail("element type " + std::to_string(type) + " is not supported in binary files");
        for (std::size_t i = 0; i < count; ++i) {
            if (in.binary) {
                const long long tag = in.size("$Elements");
                nodes.resize(info->nodes);
                for (long long& node : nodes) node = in.size("$Elements");
                out.addElement(tag, type, nodes, in.c);
            } else {
                Cursor line = elementLine(in, total + i, numElements);
                const long long tag = line.integer("element");
                out.addElement(tag, type, restAsIntegers(line), line);
            }
        }
        total += count;
    }
    if (total != numElements)
        in.c.fail("$Elements announces " + std::to_string(numElements) + " elements but its blocks hold " +
                  std::to_string(total));
}

}  // namespace

VolumeMesh readGmsh(std::string_view content, const std::string& path) {
    Cursor c(content, path);
    GmshInput in{c};

    // $MeshFormat: version, file type (0 ASCII, 1 binary), data size; binary files add an int 1
    // written in the file's byte order
    c.expect("$MeshFormat", "the header");
    const std::string version(c.token("$MeshFormat"));
    const long long fileType = c.integer("$MeshFormat");
    const long long dataSize = c.integer("$MeshFormat");
    const bool v4 = version == "4.1";
    if (!v4 && version.rfind("2.", 0) != 0 && version != "2")
        c.fail("Gmsh format version " + version + " is not supported (expected 2.2 or 4.1)");
    if (fileType != 0 && fileType != 1) c.fail("bad file type " + std::to_string(fileType) + " in $MeshFormat");
    in.binary = fileType == 1;
    if (in.binary) {
        if (v4 ? (dataSize != 4 && dataSize != 8) : dataSize != 8)
            c.fail("unsupported data size " + std::to_string(dataSize) + " in $MeshFormat");
        in.sizeBytes = static_cast<int>(dataSize);
        c.skipLine();
        const auto one = c.binary<std::int32_t>(false, "$MeshFormat");
        if (one != 1 && loadScalar<std::int32_t>(reinterpret_cast<const char*>(&one), true) != 1)
            c.fail("bad byte-order mark in $MeshFormat");
        in.swap = one != 1;
    }
    c.expect("$EndMeshFormat", "$MeshFormat");

    MeshBuilder builder(path, std::string("gmsh-") + (v4 ? "4.1" : "2.2") + (in.binary ? "-binary" : "-ascii"));
    GmshMesh mesh(builder);
    bool haveNodes = false, haveElements = false;

    // Sections: $Nodes and $Elements are parsed, others skipped up to their $End line
    while (c.skipSpace()) {
        const std::string name(c.token("the sections"));
        if (name.empty() || name[0] != '$') c.fail("expected a section such as $Nodes, got '" + name + "'");
        const std::string end = "$End" + name.substr(1);
        if (name == "$Nodes") {
            if (haveNodes) c.fail("more than one $Nodes section");
            v4 ? readNodes41(in, mesh) : readNodes22(in, mesh);
            haveNodes = true;
        } else if (name == "$Elements") {
            if (!haveNodes) c.fail("$Elements before $Nodes");
            if (haveElements) c.fail("more than one $Elements section");
            v4 ? readElements41(in, mesh) : readElements22(in, mesh);
            haveElements = true;
        } else {
            if (!c.skipPast(end)) c.fail("section " + name + " has no " + end);
            continue;
        }
        // The section must end exactly where its announced content ends
        std::string_view closing = c.token(name.c_str());
        if (closing != end)
            c.fail("expected " + end + " after the announced content of " + name + ", got '" +
                   std::string(closing.substr(0, 40)) + "'");
    }
    if (!haveNodes) c.fail("no $Nodes section");
    if (!haveElements) c.fail("no $Elements section");
    return builder.finish();
}

}  // namespace soro::mesh::detail
