#include "mesh/ObjReader.h"

#include "mesh/Cursor.h"
#include "mesh/MeshBuilder.h"

#include <vector>

namespace soro::mesh::detail {

namespace {

// Statements soro reads past: attributes, grouping, display and free-form geometry.
bool isIgnoredStatement(std::string_view word) {
    static const char* words[] = {"vt",       "vn",       "vp",    "o",         "g",         "s",
                                  "mtllib",   "usemtl",   "mg",    "cstype",    "deg",       "bmat",
                                  "step",     "curv",     "curv2", "surf",      "parm",      "trim",
                                  "hole",     "scrv",     "sp",    "end",       "con",       "bevel",
                                  "c_interp", "d_interp", "lod",   "shadow_obj", "trace_obj", "ctech",
                                  "stech",    "call",     "csh",   "maplib",    "usemap"};
    for (const char* w : words)
        if (word == w) return true;
    return false;
}

}  // namespace

VolumeMesh readObj(std::string_view content, const std::string& path) {
    MeshBuilder builder(path, "obj");
    VolumeMesh& mesh = builder.mesh();
    Cursor file(content, path);
    std::vector<int> polygon;
    while (file.remaining() > 0) {
        Cursor line = file.restOfLine();
        if (!line.skipSpace()) continue;
        const std::string_view word = line.token("an OBJ statement");
        if (word[0] == '#') continue;
        if (word == "v") {
            Eigen::Vector3d p;
            for (int c = 0; c < 3; ++c) p[c] = line.real("an OBJ vertex coordinate");
            // then the weight w, or (a common extension) a colour r g b: numbers, not used; a
            // comment may end the line
            while (line.skipSpace()) {
                const std::string_view extra = line.token("an OBJ vertex value");
                double value = 0;
                if (extra[0] == '#') break;
                if (!parseReal(extra, value))
                    line.fail("expected a number after the OBJ vertex coordinates, got '" + std::string(extra) + "'");
            }
            mesh.points.push_back(p);
        } else if (word == "f" || word == "l" || word == "p") {
            polygon.clear();
            while (line.skipSpace()) {
                const std::string_view reference = line.token("an OBJ vertex reference");
                if (reference[0] == '#') break;  // a comment ends the line
                // i, i/t, i/t/n or i//n: the vertex index is the part before the first '/'
                long long index = 0;
                if (!parseInteger(reference.substr(0, reference.find('/')), index) || index == 0)
                    line.fail("expected a vertex index (1-based, or negative from the last vertex) in an OBJ '" +
                              std::string(word) + "' statement, got '" + std::string(reference) + "'");
                const long long count = static_cast<long long>(mesh.points.size());
                const long long zeroBased = index > 0 ? index - 1 : count + index;
                if (zeroBased < 0 || zeroBased >= count)
                    line.fail("OBJ '" + std::string(word) + "' refers to vertex " + std::string(reference) + ", but " +
                              std::to_string(count) + " vertices are defined before it");
                polygon.push_back(static_cast<int>(zeroBased));
            }
            if (polygon.empty()) {
                line.fail("an OBJ '" + std::string(word) + "' statement without vertices");
            } else if (word == "f") {
                builder.addPolygon(polygon);
            } else if (word == "p" || polygon.size() == 1) {
                builder.drop({"point", "points"}, static_cast<int>(word == "p" ? polygon.size() : 1));
            } else {
                builder.drop({"line", "lines"});
            }
        } else if (!isIgnoredStatement(word)) {
            line.fail("unknown OBJ statement '" + std::string(word) + "'");
        }
    }
    return builder.finish();
}

}  // namespace soro::mesh::detail
