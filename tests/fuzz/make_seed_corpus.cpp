// Writes the fuzzers' seed corpora and the scene dictionary:
//   fuzz_seed_corpus SOURCE_DIR OUTPUT_DIR
//   OUTPUT_DIR/gmsh, vtk_legacy, vtk_xml, surface   the test mesh of tests/mesh/MeshWriters.h in
//                                                   every encoding, plus the shipped coarse beam mesh
//   OUTPUT_DIR/scene, sweep                         the shipped scenes and sweep files (not their
//                                                   includes), their file references made absolute
//                                                   so that they resolve wherever the fuzzer places
//                                                   the input, large meshes replaced by small grids
//   OUTPUT_DIR/support                              their included files, rewritten the same way
//   OUTPUT_DIR/scene.dict                           every component and attribute name, from the
//                                                   registry (libFuzzer dictionary format)
#include "../mesh/MeshWriters.h"
#include "core/Component.h"
#include "core/Registry.h"
#include "mesh/MeshReader.h"

#include <pugixml.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using namespace soro::mesh::testing;

namespace {

constexpr std::uintmax_t kMaxSeedMeshBytes = 32 * 1024;
constexpr long kMaxSeedGridCells = 64;

void write(const fs::path& path, const std::string& bytes) {
    fs::create_directories(path.parent_path());
    std::ofstream out(path, std::ios::binary);
    out << bytes;
    if (!out) throw std::runtime_error("cannot write " + path.string());
}

std::string read(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    return bytes.str();
}

void writeMeshSeeds(const fs::path& sourceDir, const fs::path& out) {
    const TestMesh m = makeTestMesh();
    write(out / "gmsh/box22_ascii.msh", gmsh22(m, false));
    write(out / "gmsh/box22_binary.msh", gmsh22(m, true));
    write(out / "gmsh/box22_binary_big_endian.msh", gmsh22(m, true, true));
    write(out / "gmsh/box41_ascii.msh", gmsh41(m, false));
    write(out / "gmsh/box41_binary.msh", gmsh41(m, true));
    write(out / "gmsh/beam_coarse.msh", read(sourceDir / "scenes/beam/beam_coarse.msh"));
    for (bool binary : {false, true})
        for (bool layout51 : {false, true})
            for (bool doublePoints : {false, true})
                write(out / ("vtk_legacy/box_" + std::string(binary ? "binary" : "ascii") + (layout51 ? "_51" : "_30") +
                             (doublePoints ? "_double" : "_float") + ".vtk"),
                      vtkLegacy(m, binary, layout51, doublePoints));
    const std::pair<VtuEncoding, const char*> encodings[] = {
        {VtuEncoding::Ascii, "ascii"},          {VtuEncoding::Base64, "base64"},
        {VtuEncoding::Base64Zlib, "base64_zlib"}, {VtuEncoding::AppendedRaw, "appended_raw"},
        {VtuEncoding::AppendedRawZlib, "appended_raw_zlib"}, {VtuEncoding::AppendedBase64, "appended_base64"}};
    for (const auto& [encoding, name] : encodings)
        for (int variant = 0; variant < 2; ++variant) {
            VtuOptions o;
            o.encoding = encoding;
            o.float64 = o.int64 = o.header64 = variant == 1;
            o.bigEndian = variant == 1;
            write(out / ("vtk_xml/box_" + std::string(name) + (variant ? "_64_big_endian" : "_32") + ".vtu"), vtu(m, o));
        }
    write(out / "surface/box_ascii.stl", stlAscii(m));
    write(out / "surface/box_binary.stl", stlBinary(m));
    write(out / "surface/box.obj", obj(m));
    write(out / "surface/box.ply", ply(m));
}

// A seed must build in milliseconds, or it takes a fuzzing budget by itself: a mesh loader whose file
// is larger than kMaxSeedMeshBytes becomes a GridMesh of 4 x 4 x 4 cells over the mesh's bounding
// box (the cable and effector points of the shipped scenes lie inside it), and a larger GridMesh
// gets 4 x 4 x 4 cells.
void shrinkToGrid(pugi::xml_node element, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    const std::string name = element.attribute("name").value();
    while (element.first_attribute()) element.remove_attribute(element.first_attribute());
    element.set_name("GridMesh");
    element.append_attribute("name") = name.c_str();
    std::ostringstream min, max;
    min << lo.x() << ' ' << lo.y() << ' ' << lo.z();
    max << hi.x() << ' ' << hi.y() << ' ' << hi.z();
    element.append_attribute("min") = min.str().c_str();
    element.append_attribute("max") = max.str().c_str();
    element.append_attribute("n") = "4 4 4";
}

class SeedWriter {
public:
    explicit SeedWriter(fs::path support) : support_(std::move(support)) {}

    // Rewrites the scene or sweep file at `path` for fuzzing; returns its text.
    std::string rewrite(const fs::path& path) {
        pugi::xml_document doc;
        if (!doc.load_file(path.c_str())) throw std::runtime_error("cannot parse " + path.string());
        rewriteChildren(doc, path.parent_path());
        std::ostringstream text;
        doc.save(text, "  ");
        return text.str();
    }

private:
    void rewriteChildren(pugi::xml_node node, const fs::path& dir) {
        for (pugi::xml_node child : node.children()) {
            const std::string element = child.name();
            for (pugi::xml_attribute a : child.attributes()) {
                const std::string name = a.name();
                const fs::path target = dir / a.value();
                // Only references to existing files: output file names stay as they are.
                if ((name != "filename" && name != "file" && name != "scene") || !fs::path(a.value()).is_relative() ||
                    !fs::is_regular_file(target))
                    continue;
                if (target.extension() == ".xml") {
                    a.set_value(included(target).c_str());
                } else if (fs::file_size(target) > kMaxSeedMeshBytes && element.size() > 6 &&
                           element.compare(element.size() - 6, 6, "Loader") == 0) {
                    const soro::mesh::VolumeMesh mesh = soro::mesh::readMesh(target.string());
                    Eigen::Vector3d lo = mesh.points.front(), hi = lo;
                    for (const Eigen::Vector3d& p : mesh.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
                    shrinkToGrid(child, lo, hi);
                    break;
                } else {
                    a.set_value(fs::weakly_canonical(target).c_str());
                }
            }
            if (element == "GridMesh") {
                std::istringstream n(child.attribute("n").value());
                long cells = 1, k = 0;
                while (n >> k) cells *= k;
                if (cells > kMaxSeedGridCells) child.attribute("n").set_value("4 4 4");
            }
            rewriteChildren(child, dir);
        }
    }

    // An included file, rewritten the same way into the support directory (once).
    std::string included(const fs::path& path) {
        const std::string key = fs::weakly_canonical(path).string();
        auto [it, added] = written_.emplace(key, "");
        if (added) {
            it->second = (support_ / (std::to_string(written_.size()) + "_" + path.filename().string())).string();
            write(it->second, rewrite(path));
        }
        return it->second;
    }

    fs::path support_;
    std::map<std::string, std::string> written_;
};

int writeXmlSeeds(const fs::path& sourceDir, const fs::path& out) {
    SeedWriter writer(fs::absolute(out / "support"));
    int written = 0;
    for (const auto& entry : fs::recursive_directory_iterator(sourceDir / "scenes")) {
        if (entry.path().extension() != ".xml" || entry.path().parent_path().filename() == "include") continue;
        pugi::xml_document doc;
        if (!doc.load_file(entry.path().c_str())) continue;
        const bool sweep = std::string(doc.document_element().name()) == "Sweep";
        // A loader with a transform has a bounding box of its own: not a seed.
        if (doc.find_node([](pugi::xml_node n) { return n.attribute("rotation") || n.attribute("translation"); })) continue;
        std::string name = fs::relative(entry.path(), sourceDir / "scenes").string();
        for (char& c : name)
            if (c == '/') c = '_';
        write(out / (sweep ? "sweep" : "scene") / name, writer.rewrite(entry.path()));
        ++written;
    }
    return written;
}

// libFuzzer dictionary: "<Name" for every element, " name=\"" for every attribute.
void writeSceneDictionary(const fs::path& path) {
    soro::Registry registry;
    soro::registerBuiltinComponents(registry);
    std::set<std::string> words{"<Node", "</Node>", "<Include", "<RequiredPlugin", "/>", "@../", "@/", "\"1e308\"",
                                "\"-1\"", "\"nan\"", "\"0 0 0\"", "\"true\"", "\"false\""};
    for (const soro::ComponentInfo* info : registry.getComponents()) {
        words.insert("<" + info->name);
        const std::unique_ptr<soro::Component> component = info->create();
        for (const soro::AttributeBase* a : component->getAttributes()) words.insert(" " + a->getName() + "=\"");
    }
    std::ostringstream dict;
    for (const std::string& w : words) {
        dict << '"';
        for (char c : w) {
            if (c == '"' || c == '\\') dict << '\\';
            dict << c;
        }
        dict << "\"\n";
    }
    write(path, dict.str());
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::cerr << "usage: fuzz_seed_corpus SOURCE_DIR OUTPUT_DIR\n";
        return 2;
    }
    try {
        const fs::path sourceDir = argv[1], out = argv[2];
        writeMeshSeeds(sourceDir, out);
        const int scenes = writeXmlSeeds(sourceDir, out);
        writeSceneDictionary(out / "scene.dict");
        std::cout << "seed corpora in " << out.string() << " (" << scenes << " scenes and sweep files)\n";
    } catch (const std::exception& e) {
        std::cerr << "fuzz_seed_corpus: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
