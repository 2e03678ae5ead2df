// The catalogue of bad inputs of docs/errors.md, one TEST per entry. Each entry's files are written
// to a fresh directory and read from there by relative names, as `soro check scene.xml` run in that
// directory reads them; the test asserts the exact message, the file, the line and the column of
// the first diagnostic (positions found in the test's own text: 1 + offset of a token), then runs
// the soro command of this build and expects exactly the line docs/errors.md quotes, and exit code 2.
// The ErrorCatalogueDocument tests check docs/errors.md against this table: at least 25 entries,
// each with its command, its printed line and its input, and no quoted message that no test asserts.
#include "../core/SceneTestUtil.h"
#include "../softbody/SoftTestUtil.h"

#include "sweep/SweepFile.h"

#include <algorithm>
#include <functional>
#include <map>
#include <stdexcept>

using namespace soro;
using namespace soro::test;
namespace fs = std::filesystem;

namespace {

struct File {
    std::string name, text;
};

struct Entry {
    std::string name;          // the TEST and the "Test:" line of the entry's section of docs/errors.md
    std::vector<File> files;   // written to the entry's directory
    std::function<void(const fs::path&)> prepare;  // more set-up in that directory (directories, libraries)
    std::string input;         // the file soro reads
    bool sweep = false;        // a sweep file (soro sweep), else a scene (soro check)
    std::vector<AttributeOverride> overrides;  // --set PATH=VALUE
    std::string at;            // the file the diagnostic points into ("" : the command line)
    std::string token;         // its first occurrence in `at` gives the line and column
    std::string message;       // exact, as printed after "error: "
    // A mesh error quotes the mesh file and, for ASCII content, its line: `meshToken`'s line in
    // `meshFile` ("<end>": the end of the file, where a truncated file stops).
    std::string meshFile, meshToken;
    std::vector<std::string> shown;  // texts docs/errors.md shows verbatim (the inputs)
};

// ---- inputs shared by several entries ----

// One tetrahedron, 10 mm edges along the axes; Gmsh node tags 1-4 are nodes 0-3.
const std::string kGmsh = R"($MeshFormat
2.2 0 8
$EndMeshFormat
$Nodes
4
1 0 0 0
2 10 0 0
3 0 10 0
4 0 0 10
$EndNodes
$Elements
1
1 4 2 0 1 1 2 3 4
$EndElements
)";

const std::string kVtk = R"(# vtk DataFile Version 3.0
one tetrahedron
ASCII
DATASET UNSTRUCTURED_GRID
POINTS 4 double
0 0 0
10 0 0
0 10 0
0 0 10
CELLS 1 5
4 0 1 2 3
CELL_TYPES 1
10
)";

// `text` with `from` (which must occur) replaced by `to` at its first occurrence.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << "not in the text: " << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
}

// A soft body on the mesh file `mesh`, with `extra` lines before its solver.
std::string softScene(const std::string& mesh, const std::string& extra = "") {
    return R"(<Node name="root" gravity="0 0 0">
    <Node name="Body">
        <MeshLoader name="loader" filename=")" + mesh + R"("/>
        <MechanicalObject name="dofs" src="@loader"/>
        <TetrahedronFEMForceField name="fem" youngModulus="150" poissonRatio="0.45"/>
)" + extra + R"(        <StaticSolver/>
    </Node>
</Node>
)";
}

// A scene reading the mesh file `mesh`, whose text is `text`: the error is at 'filename'.
Entry meshEntry(const std::string& name, const std::string& mesh, const std::string& text, const std::string& meshToken,
                const std::string& message) {
    Entry e{name, {{"scene.xml", softScene(mesh)}, {mesh, text}}};
    e.input = e.at = "scene.xml";
    e.token = "filename=";
    e.message = "MeshLoader 'loader': attribute 'filename': " + message;
    e.meshFile = mesh;
    e.meshToken = meshToken;
    e.shown = {text};
    return e;
}

// A 100 x 10 x 10 mm beam clamped at x = 0 (beam.vtk: 10 x 2 x 2 box cells), with a cable through
// `points`; `cable` is the cable's element.
const std::string kCable = R"(<CableConstraint name="north" pullPoint="-10 5 9"/>)";
const std::string kCablePoints = "50 5 9  99 5 9";

std::string cableScene(const std::string& cable = kCable, const std::string& points = kCablePoints) {
    return R"(<Node name="root" gravity="0 0 0">
    <Node name="Beam">
        <MeshLoader name="loader" filename="beam.vtk"/>
        <MechanicalObject name="dofs" src="@loader"/>
        <TetrahedronFEMForceField name="fem" youngModulus="150" poissonRatio="0.45"/>
        <BoxROI name="clamp" box="-1 -1 -1 0.001 11 11"/>
        <FixedConstraint indices="@clamp.indices"/>
        <StaticSolver/>
        <ConstraintSolver/>
        <Node name="North">
            <MechanicalObject name="points" position=")" + points + R"("/>
            )" + cable + R"(
            <BarycentricMapping/>
        </Node>
    </Node>
</Node>
)";
}

void writeBeamMesh(const fs::path& dir) { writeBoxVtk((dir / "beam.vtk").string(), fem::Vec3(100, 10, 10), 10, 2, 2); }

Entry cableEntry(const std::string& name, const std::string& cable, const std::string& points, const std::string& token,
                 const std::string& message, const std::string& shown) {
    Entry e{name, {{"scene.xml", cableScene(cable, points)}}, writeBeamMesh, "scene.xml"};
    e.at = "scene.xml";
    e.token = token;
    e.message = message;
    e.shown = {shown, cableScene()};
    return e;
}

// A scene loading libwidgets.so: a copy of bad plugin `kind` of tests/examples/bad_plugins.cpp.
const std::string kPluginScene = R"(<Node name="root">
    <RequiredPlugin name="widgets" path="libwidgets.so"/>
</Node>
)";

Entry pluginEntry(const std::string& name, int kind, const std::string& message) {
    auto copy = [kind](const fs::path& dir) {
        const fs::path library = fs::path(SORO_BINARY_DIR) / "lib" / ("libsoro_bad_plugin_" + std::to_string(kind) + ".so");
        ASSERT_TRUE(fs::exists(library)) << library;
        fs::copy_file(library, dir / "libwidgets.so", fs::copy_options::overwrite_existing);
    };
    Entry e{name, {{"scene.xml", kPluginScene}}, copy, "scene.xml"};
    e.at = "scene.xml";
    e.token = "path=";
    e.message = "RequiredPlugin 'widgets': " + message;
    e.shown = {kPluginScene};
    return e;
}

// A scene of one file, shown in full.
Entry sceneEntry(const std::string& name, const std::string& xml, const std::string& token, const std::string& message) {
    Entry e{name, {{"scene.xml", xml}}, nullptr, "scene.xml"};
    e.at = "scene.xml";
    e.token = token;
    e.message = message;
    e.shown = {xml};
    return e;
}

const std::string kArmScene = R"(<Node name="root">
    <Node name="Arm">
        <RigidBody name="bob" mass="1"/>
        <PinJoint name="hinge" child="@bob"/>
    </Node>
</Node>
)";

// ---- the catalogue, in the order of docs/errors.md ----

const std::vector<Entry>& catalogue() {
    static const std::vector<Entry> entries = [] {
        std::vector<Entry> c;
        // Scene XML syntax
        c.push_back(sceneEntry("MismatchedClosingTag", R"(<Node name="root">
    <Node name="Arm">
        <RigidBody name="bob" mass="1"/>
        <PinJoint name="hinge" child="@bob"/>
    </Nod>
</Node>
)", "Nod>", "malformed XML: Start-end tags mismatch"));
        c.push_back(sceneEntry("UnquotedAttributeValue", R"(<Node name="root">
    <RigidBody name="bob" mass=1/>
    <PinJoint name="hinge" child="@bob"/>
</Node>
)", "1/>", "malformed XML: Error parsing element attribute"));
        // Names
        c.push_back(sceneEntry("UnknownComponent", R"(<Node name="root">
    <RigidBody name="bob" mass="1"/>
    <PinJiont name="hinge" child="@bob"/>
</Node>
)", "<PinJiont", "unknown component 'PinJiont' (did you mean 'PinJoint'?)"));
        c.push_back(sceneEntry("UnknownAttribute", R"(<Node name="root">
    <RigidBody name="bob" mass="1"/>
    <PinJoint name="hinge" child="@bob" axsi="0 1 0"/>
</Node>
)", "axsi=", "PinJoint 'hinge': unknown attribute 'axsi' (did you mean 'axis'?)"));
        c.push_back(sceneEntry("MissingRequiredAttribute", R"(<Node name="root">
    <RigidBody name="bob" mass="1"/>
    <PinJoint name="hinge"/>
</Node>
)", "<PinJoint", "PinJoint 'hinge': missing required attribute 'child' (The body this joint moves)"));
        // Values
        c.push_back(sceneEntry("WrongValueType", R"(<Node name="root">
    <RigidBody name="bob" mass="abc"/>
    <PinJoint name="hinge" child="@bob"/>
</Node>
)", "mass=", "RigidBody 'bob': attribute 'mass': expected a number, got 'abc'"));
        c.push_back(sceneEntry("WrongNumberOfValues", R"(<Node name="root">
    <RigidBody name="bob" mass="1"/>
    <PinJoint name="hinge" child="@bob" axis="0 1"/>
</Node>
)", "axis=", "PinJoint 'hinge': attribute 'axis': expected 3 numbers, got 2"));
        c.push_back(sceneEntry("MisspelledChoice", R"(<Node name="root">
    <MultibodyIntegrator method="RungeKuttaMersen"/>
    <RigidBody name="bob" mass="1"/>
    <PinJoint name="hinge" child="@bob"/>
</Node>
)", "method=", "MultibodyIntegrator 'MultibodyIntegrator': attribute 'method': expected one of RungeKuttaMerson, "
               "RungeKuttaFeldberg, RungeKutta3, SemiExplicitEuler2, Verlet, got 'RungeKuttaMersen' (did you mean 'RungeKuttaMerson'?)"));
        c.push_back(sceneEntry("NegativeMass", R"(<Node name="root">
    <RigidBody name="bob" mass="-1"/>
    <PinJoint name="hinge" child="@bob"/>
</Node>
)", "mass=", "RigidBody 'bob': attribute 'mass': expected a value >= 0, got -1"));
        c.push_back(sceneEntry("ZeroTimeStep", R"(<Node name="root" dt="0">
    <RigidBody name="bob" mass="1"/>
    <PinJoint name="hinge" child="@bob"/>
</Node>
)", "dt=", "Node 'root': attribute 'dt': expected a value > 0, got 0"));
        {
            const std::string fem = R"(        <TetrahedronFEMForceField name="fem" youngModulus="150" poissonRatio="0.5"/>)";
            Entry e{"PoissonRatioOneHalf",
                    {{"scene.xml", replaced(softScene("beam.msh"), R"(poissonRatio="0.45")", R"(poissonRatio="0.5")")}, {"beam.msh", kGmsh}}};
            e.input = e.at = "scene.xml";
            e.token = "poissonRatio=";
            e.message = "TetrahedronFEMForceField 'fem': attribute 'poissonRatio': expected a value < 0.5, got 0.5";
            e.shown = {fem, kGmsh};
            c.push_back(e);
        }
        c.push_back(sceneEntry("NonFiniteAttribute", R"(<Node name="root">
    <RigidBody name="bob" mass="1" position="0 nan 0"/>
    <PinJoint name="hinge" child="@bob"/>
</Node>
)", "position=", "RigidBody 'bob': attribute 'position': expected a finite number, got 'nan'"));
        // Links
        c.push_back(sceneEntry("BrokenLink", R"(<Node name="root">
    <RigidBody name="bob" mass="1"/>
    <PinJoint name="hinge" child="@nothing"/>
</Node>
)", "child=", "PinJoint 'hinge': attribute 'child': broken link '@nothing': no component named 'nothing' in / or its ancestors"));
        c.push_back(sceneEntry("LinkToTheWrongKindOfComponent", R"(<Node name="root">
    <RigidBody name="bob" mass="1"/>
    <PinJoint name="hinge" child="@bob"/>
    <PinJoint name="hinge2" child="@hinge"/>
</Node>
)", "child=\"@hinge\"", "PinJoint 'hinge2': attribute 'child': link '@hinge' refers to PinJoint 'hinge', expected a RigidBody"));
        c.push_back(sceneEntry("LinkedValueOutOfRange", R"(<Node name="root">
    <Value name="m" value="-3"/>
    <RigidBody name="bob" mass="@m.value"/>
    <PinJoint name="hinge" child="@bob"/>
</Node>
)", "mass=", "RigidBody 'bob': attribute 'mass': value from '@m.value': expected a value >= 0, got -3"));
        // Outputs
        c.push_back(sceneEntry("TwoOutputsInOneFile", R"(<Node name="root">
    <RigidBody name="bob" mass="1"/>
    <PinJoint name="hinge" child="@bob"/>
    <WriteState name="trace" filename="out.csv"/>
    <WriteState name="final" filename="./out.csv" at="end"/>
</Node>
)", "filename=\"./out.csv\"",
                               "WriteState 'final': attribute 'filename': writes './out.csv', as WriteState 'trace' (scene.xml:4:5) does: "
                               "two outputs in one file would corrupt each other; give one of them another filename"));
        // Files
        {
            Entry e{"MissingMeshFile", {{"scene.xml", softScene("beam.msh")}}, nullptr, "scene.xml"};
            e.at = "scene.xml";
            e.token = "filename=";
            e.message = "MeshLoader 'loader': attribute 'filename': beam.msh: cannot open the file: no such file";
            e.meshFile = "beam.msh";
            e.shown = {softScene("beam.msh")};
            c.push_back(e);
        }
        {
            // Unreadable: a directory (chmod 000 would not stop root from reading a file).
            Entry e{"MeshFileIsADirectory", {{"scene.xml", softScene("beam.msh")}},
                    [](const fs::path& dir) { fs::create_directory(dir / "beam.msh"); }, "scene.xml"};
            e.at = "scene.xml";
            e.token = "filename=";
            e.message = "MeshLoader 'loader': attribute 'filename': beam.msh: cannot open the file: it is a directory";
            e.meshFile = "beam.msh";
            c.push_back(e);
        }
        c.push_back(sceneEntry("MissingInclude", R"(<Node name="root">
    <Include file="arm.xml"/>
</Node>
)", "file=", "file not found: 'arm.xml'"));
        {
            // A directory where the included file should be (was: read as an empty, malformed XML file).
            Entry e = sceneEntry("IncludeIsADirectory", R"(<Node name="root">
    <Include file="arm.xml"/>
</Node>
)", "file=", "'arm.xml' is a directory, not a scene file");
            e.prepare = [](const fs::path& dir) { fs::create_directory(dir / "arm.xml"); };
            c.push_back(e);
        }
        {
            const std::string scene = "<Node name=\"root\">\n    <Include file=\"arm.xml\"/>\n</Node>\n";
            const std::string arm = "<Group>\n    <Include file=\"scene.xml\"/>\n</Group>\n";
            Entry e{"CyclicInclude", {{"scene.xml", scene}, {"arm.xml", arm}}, nullptr, "scene.xml"};
            e.at = "arm.xml";
            e.token = "file=";
            e.message = "Include: cyclic include: scene.xml -> arm.xml -> scene.xml";
            e.shown = {arm};
            c.push_back(e);
        }
        // Meshes: structure (reader)
        c.push_back(meshEntry("TruncatedGmshMesh", "beam.msh", kGmsh.substr(0, kGmsh.find("$EndElements")), "<end>",
                              "beam.msh:14: unexpected end of file in $Elements (truncated file?)"));
        c.push_back(meshEntry("TruncatedVtkMesh", "beam.vtk", kVtk.substr(0, kVtk.find("0 0 10") + 3), "<end>",
                              "beam.vtk:9: unexpected end of file in POINTS (truncated file?)"));
        c.push_back(meshEntry("NotANumberInAMesh", "beam.msh", replaced(kGmsh, "3 0 10 0", "3 0 1O 0"), "1O",
                              "beam.msh:8: expected a number in $Nodes, got '1O'"));
        c.push_back(meshEntry("ElementWithTooFewNodes", "beam.msh", replaced(kGmsh, "1 4 2 0 1 1 2 3 4", "1 4 2 0 1 1 2 3"),
                              "1 4 2 0 1", "beam.msh:13: element 1 (tetrahedron): expected 4 node tags, got 3"));
        c.push_back(meshEntry("GmshNodeTagOutOfRange", "beam.msh", replaced(kGmsh, "1 4 2 0 1 1 2 3 4", "1 4 2 0 1 1 2 3 9"),
                              "1 4 2 0 1", "beam.msh:13: element 1 refers to node tag 9, which is not in $Nodes"));
        c.push_back(meshEntry("VtkPointIndexOutOfRange", "beam.vtk", replaced(kVtk, "4 0 1 2 3", "4 0 1 2 7"), "",
                              "beam.vtk: cell 0 refers to point 7, but the file has 4 points"));
        c.back().shown.push_back(kVtk);
        c.push_back(meshEntry("NotAMeshFile", "beam.msh", replaced(kGmsh, "$MeshFormat\n", "$MeshFromat\n"), "",
                              "beam.msh: not a Gmsh, VTK legacy, VTK XML, STL, OBJ or PLY file"));
        // Meshes: geometry (validation)
        c.push_back(meshEntry("InvertedTetrahedron", "beam.msh", replaced(kGmsh, "1 4 2 0 1 1 2 3 4", "1 4 2 0 1 1 3 2 4"), "",
                              "beam.msh: tetrahedron 0 (nodes 0 2 1 3) is inverted (volume -166.667 mm^3); set reorient=\"true\" to fix it"));
        c.push_back(meshEntry("DegenerateTetrahedron", "beam.vtk", replaced(kVtk, "0 0 10\n", "10 10 0\n"), "",
                              "beam.vtk: tetrahedron 0 (nodes 0 1 2 3) is degenerate (volume 0 mm^3, longest edge 14.1421 mm)"));
        c.push_back(meshEntry("NonFiniteMeshCoordinate", "beam.msh", replaced(kGmsh, "3 0 10 0", "3 0 nan 0"), "",
                              "beam.msh: point 2 has a non-finite coordinate (0 nan 0)"));
        // Soft bodies and cables
        {
            const std::string fixed = R"(        <FixedConstraint name="clamp" indices="0 4"/>)";
            Entry e{"FixedConstraintIndexOutOfRange", {{"scene.xml", softScene("beam.msh", fixed + "\n")}, {"beam.msh", kGmsh}}};
            e.input = e.at = "scene.xml";
            e.token = "indices=";
            e.message = "FixedConstraint 'clamp': attribute 'indices': index 4 is out of range (the body has 4 nodes)";
            e.shown = {fixed, kGmsh};
            c.push_back(e);
        }
        {
            const std::string cable = R"(<CableConstraint name="north" pullPoint="-10 5 9" indices="0 2"/>)";
            c.push_back(cableEntry("CableIndexOutOfRange", cable, kCablePoints, "indices=\"0 2\"",
                                   "CableConstraint 'north': attribute 'indices': index 2 is out of range (MechanicalObject 'points' has 2 points)",
                                   cable));
        }
        {
            const std::string cable = R"(<CableActuator name="north" pullPoint="-10 5 9" minForce="5" maxForce="1"/>)";
            c.push_back(cableEntry("ContradictoryCableLimits", cable, kCablePoints, "maxForce=",
                                   "CableActuator 'north': attribute 'maxForce': contradictory limits: minForce (5) > maxForce (1)", cable));
        }
        {
            const std::string points = "50 5 9  99 5 30";
            c.push_back(cableEntry("CablePointFarFromTheMesh", kCable, points, "<BarycentricMapping",
                                   "BarycentricMapping 'BarycentricMapping': attribute 'maxDistance': MechanicalObject 'points': point 1 "
                                   "(99 5 30) is 20 mm from the mesh (maxDistance 5 mm)",
                                   R"(<MechanicalObject name="points" position=")" + points + R"("/>)"));
        }
        // Cavities: a tetrahedral chamber in the cable beam's North node.
        {
            const std::string points = "50 4 4  52 4 4  50 6 4  50 4 7";
            const std::string shownPoints = R"(<MechanicalObject name="points" position=")" + points + R"("/>)";
            const std::string open = R"(<SurfacePressureConstraint name="cavity" triangles="0 2 1  0 1 3  0 3 2" value="1"/>)";
            Entry e = cableEntry("OpenCavitySurface", open, points, "triangles=",
                                 "SurfacePressureConstraint 'cavity': attribute 'triangles': the cavity's surface is not a closed, "
                                 "consistently oriented surface: 3 open edges used by one triangle only (1-3, 2-1, 3-2) (if it is "
                                 "open on purpose, e.g. cut by symmetry planes through the origin, give allowOpen=\"true\")",
                                 open);
            e.shown.push_back(shownPoints);
            c.push_back(e);
            const std::string inward =
                R"(<SurfacePressureConstraint name="cavity" triangles="0 1 2  0 3 1  0 2 3  1 3 2" value="1"/>)";
            e = cableEntry("CavityNormalsIntoTheAir", inward, points, "triangles=",
                           "SurfacePressureConstraint 'cavity': attribute 'triangles': the cavity's volume at rest is -2 mm3: its "
                           "triangles' normals point into the air (soro's convention is out of the air): give flipNormal=\"true\"",
                           inward);
            e.shown.push_back(shownPoints);
            c.push_back(e);
        }
        // Plugins
        c.push_back(pluginEntry("PluginBuiltAgainstAnotherVersion", 1,
                                "'libwidgets.so' was built against soro-0.0, but this is " SORO_PLUGIN_ABI " (rebuild the plugin)"));
        c.push_back(pluginEntry("PluginWithoutRegistrationFunction", 2,
                                "'libwidgets.so' has no registration function (soro_plugin_register; declare it with SORO_PLUGIN(...))"));
        c.push_back(pluginEntry("PluginRegistrationThrows", 3, "registration failed: database of widgets unavailable"));
        // Command line and sweeps
        {
            Entry e{"SetPathNamesNoElement", {{"scene.xml", kArmScene}}, nullptr, "scene.xml"};
            e.overrides = {{"Arm/hinj.axis", "1 0 0"}};
            e.message = "no element named 'hinj' in 'Arm' (did you mean 'hinge'?)";
            e.shown = {kArmScene};
            c.push_back(e);
        }
        c.push_back(sceneEntry("SceneSetNamesNoElement", R"(<Node name="root">
    <Node name="Arm">
        <RigidBody name="bob" mass="1"/>
    </Node>
    <Set path="Arm/bobb.mass" value="2"/>
</Node>
)", "path=", "no element named 'bobb' in 'Arm' (did you mean 'bob'?)"));
        {
            const std::string sweep = R"(<Sweep scene="scene.xml" generator="grd">
    <Parameter name="mass" values="1 2"/>
    <Set path="Arm/bob.mass" value="{mass}"/>
</Sweep>
)";
            Entry e{"SweepUnknownGenerator", {{"scene.xml", kArmScene}, {"sweep.xml", sweep}}, nullptr, "sweep.xml", true};
            e.at = "sweep.xml";
            e.token = "generator=";
            e.message = "<Sweep>: attribute 'generator': expected grid, list, random or latin, got 'grd' (did you mean 'grid'?)";
            e.shown = {sweep};
            c.push_back(e);
        }
        return c;
    }();
    return entries;
}

const Entry& findEntry(const std::string& name) {
    for (const Entry& e : catalogue())
        if (e.name == name) return e;
    throw std::runtime_error("no catalogue entry " + name);
}

const std::string& fileText(const Entry& entry, const std::string& name) {
    for (const File& f : entry.files)
        if (f.name == name) return f.text;
    throw std::runtime_error(entry.name + ": no file " + name);
}

// The command docs/errors.md shows after "$ soro ", run in the entry's directory.
std::string command(const Entry& entry) {
    std::string text = (entry.sweep ? "sweep " : "check ") + entry.input;
    for (const AttributeOverride& o : entry.overrides) text += " --set " + o.path + "=\"" + o.value + "\"";
    return text;
}

// Where the diagnostic must point: file, line, column (line 0: the command line).
SourceLocation expectedLocation(const Entry& entry) {
    if (entry.at.empty()) {
        const AttributeOverride& o = entry.overrides.front();
        return {"--set " + o.path + "=" + o.value, 0, 0};
    }
    const auto [line, column] = lineColumn(fileText(entry, entry.at), entry.token);
    return {entry.at, line, column};
}

// The line soro prints: "file:line:col: error: message".
std::string printedLine(const Entry& entry) { return Diagnostic{Diagnostic::Severity::Error, expectedLocation(entry), entry.message}.str(); }

// Runs in `dir` for the lifetime of the object.
class InDirectory {
public:
    explicit InDirectory(const fs::path& dir) : previous_(fs::current_path()) { fs::current_path(dir); }
    ~InDirectory() { fs::current_path(previous_); }

private:
    fs::path previous_;
};

// `shell` run by /bin/sh: its exit code and its stdout and stderr.
CommandResult runShell(const std::string& shell) {
    FILE* pipe = popen((shell + " 2>&1").c_str(), "r");
    std::string output;
    char buffer[4096];
    while (size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
    const int status = pclose(pipe);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

// Writes the entry's files, reads its input in-process as soro would, asserts the first diagnostic,
// then runs soro itself and expects exactly the line of docs/errors.md.
void expectEntry(const std::string& name) {
    const Entry& entry = findEntry(name);
    const fs::path dir = freshDirectory("error-catalogue-" + name);
    for (const File& f : entry.files) writeFile(dir / f.name, f.text);
    if (entry.prepare) entry.prepare(dir);
    const SourceLocation where = expectedLocation(entry);
    {
        InDirectory in(dir);
        try {
            if (entry.sweep) {
                sweep::readSweepFile(entry.input);
            } else {
                SceneOptions options;
                options.overrides = entry.overrides;
                Scene::loadFile(entry.input, options);
            }
            ADD_FAILURE() << "expected an error: " << entry.message;
        } catch (const SceneError& e) {
            ASSERT_FALSE(e.diagnostics().empty());
            const Diagnostic& d = e.diagnostics().front();
            EXPECT_EQ(d.severity, Diagnostic::Severity::Error);
            EXPECT_EQ(d.location.file, where.file) << e.what();
            EXPECT_EQ(d.location.line, where.line) << e.what();
            EXPECT_EQ(d.location.column, where.column) << e.what();
            EXPECT_EQ(d.message, entry.message);
            EXPECT_EQ(e.diagnostics().size(), 1u) << e.what();
        }
    }
    // A mesh error names the mesh file and, where the reader gives it, the line.
    if (!entry.meshFile.empty()) {
        std::string quoted = entry.meshFile + ": ";
        if (!entry.meshToken.empty()) {
            const std::string& mesh = fileText(entry, entry.meshFile);
            const int line = entry.meshToken == "<end>" ? 1 + static_cast<int>(std::count(mesh.begin(), mesh.end(), '\n'))
                                                        : lineColumn(mesh, entry.meshToken).first;
            quoted = entry.meshFile + ":" + std::to_string(line) + ": ";
        }
        EXPECT_NE(entry.message.find("'filename': " + quoted), std::string::npos) << entry.message << "\nexpected: " << quoted;
    }
    const CommandResult soro = runShell("cd '" + dir.string() + "' && " SORO_BINARY_DIR "/bin/soro " + command(entry));
    EXPECT_EQ(soro.exitCode, 2) << soro.output;
    EXPECT_EQ(soro.output, printedLine(entry) + "\n");
}

// ---- docs/errors.md ----

std::string errorsDocument() {
    const std::string text = readFile(fs::path(SORO_SOURCE_DIR) / "docs" / "errors.md");
    EXPECT_FALSE(text.empty()) << "docs/errors.md is missing or empty";
    return text;
}

// The sections of docs/errors.md that name a test ("Test: `ErrorCatalogue.Name`"), by test name.
std::map<std::string, std::string> documentedEntries(const std::string& doc) {
    std::map<std::string, std::string> sections;
    size_t start = doc.find("\n### ");
    while (start != std::string::npos) {
        const size_t end = doc.find("\n##", start + 1);
        const std::string section = doc.substr(start, end == std::string::npos ? std::string::npos : end - start);
        const std::string marker = "Test: `ErrorCatalogue.";
        const size_t at = section.find(marker);
        if (at != std::string::npos) {
            const size_t from = at + marker.size();
            const std::string name = section.substr(from, section.find('`', from) - from);
            EXPECT_EQ(sections.count(name), 0u) << "two sections name " << name;
            sections[name] = section;
        }
        start = end == std::string::npos ? end : doc.find("\n### ", end);
    }
    return sections;
}

}  // namespace

// ---- one test per entry ----

TEST(ErrorCatalogue, MismatchedClosingTag) { expectEntry("MismatchedClosingTag"); }
TEST(ErrorCatalogue, UnquotedAttributeValue) { expectEntry("UnquotedAttributeValue"); }
TEST(ErrorCatalogue, UnknownComponent) { expectEntry("UnknownComponent"); }
TEST(ErrorCatalogue, UnknownAttribute) { expectEntry("UnknownAttribute"); }
TEST(ErrorCatalogue, MissingRequiredAttribute) { expectEntry("MissingRequiredAttribute"); }
TEST(ErrorCatalogue, WrongValueType) { expectEntry("WrongValueType"); }
TEST(ErrorCatalogue, WrongNumberOfValues) { expectEntry("WrongNumberOfValues"); }
TEST(ErrorCatalogue, MisspelledChoice) { expectEntry("MisspelledChoice"); }
TEST(ErrorCatalogue, NegativeMass) { expectEntry("NegativeMass"); }
TEST(ErrorCatalogue, ZeroTimeStep) { expectEntry("ZeroTimeStep"); }
TEST(ErrorCatalogue, PoissonRatioOneHalf) { expectEntry("PoissonRatioOneHalf"); }
TEST(ErrorCatalogue, NonFiniteAttribute) { expectEntry("NonFiniteAttribute"); }
TEST(ErrorCatalogue, BrokenLink) { expectEntry("BrokenLink"); }
TEST(ErrorCatalogue, LinkToTheWrongKindOfComponent) { expectEntry("LinkToTheWrongKindOfComponent"); }
TEST(ErrorCatalogue, LinkedValueOutOfRange) { expectEntry("LinkedValueOutOfRange"); }
TEST(ErrorCatalogue, TwoOutputsInOneFile) { expectEntry("TwoOutputsInOneFile"); }
TEST(ErrorCatalogue, MissingMeshFile) { expectEntry("MissingMeshFile"); }
TEST(ErrorCatalogue, MeshFileIsADirectory) { expectEntry("MeshFileIsADirectory"); }
TEST(ErrorCatalogue, MissingInclude) { expectEntry("MissingInclude"); }
TEST(ErrorCatalogue, IncludeIsADirectory) { expectEntry("IncludeIsADirectory"); }
TEST(ErrorCatalogue, CyclicInclude) { expectEntry("CyclicInclude"); }
TEST(ErrorCatalogue, TruncatedGmshMesh) { expectEntry("TruncatedGmshMesh"); }
TEST(ErrorCatalogue, TruncatedVtkMesh) { expectEntry("TruncatedVtkMesh"); }
TEST(ErrorCatalogue, NotANumberInAMesh) { expectEntry("NotANumberInAMesh"); }
TEST(ErrorCatalogue, ElementWithTooFewNodes) { expectEntry("ElementWithTooFewNodes"); }
TEST(ErrorCatalogue, GmshNodeTagOutOfRange) { expectEntry("GmshNodeTagOutOfRange"); }
TEST(ErrorCatalogue, VtkPointIndexOutOfRange) { expectEntry("VtkPointIndexOutOfRange"); }
TEST(ErrorCatalogue, NotAMeshFile) { expectEntry("NotAMeshFile"); }
TEST(ErrorCatalogue, InvertedTetrahedron) { expectEntry("InvertedTetrahedron"); }
TEST(ErrorCatalogue, DegenerateTetrahedron) { expectEntry("DegenerateTetrahedron"); }
TEST(ErrorCatalogue, NonFiniteMeshCoordinate) { expectEntry("NonFiniteMeshCoordinate"); }
TEST(ErrorCatalogue, FixedConstraintIndexOutOfRange) { expectEntry("FixedConstraintIndexOutOfRange"); }
TEST(ErrorCatalogue, CableIndexOutOfRange) { expectEntry("CableIndexOutOfRange"); }
TEST(ErrorCatalogue, ContradictoryCableLimits) { expectEntry("ContradictoryCableLimits"); }
TEST(ErrorCatalogue, CablePointFarFromTheMesh) { expectEntry("CablePointFarFromTheMesh"); }
TEST(ErrorCatalogue, OpenCavitySurface) { expectEntry("OpenCavitySurface"); }
TEST(ErrorCatalogue, CavityNormalsIntoTheAir) { expectEntry("CavityNormalsIntoTheAir"); }
TEST(ErrorCatalogue, PluginBuiltAgainstAnotherVersion) { expectEntry("PluginBuiltAgainstAnotherVersion"); }
TEST(ErrorCatalogue, PluginWithoutRegistrationFunction) { expectEntry("PluginWithoutRegistrationFunction"); }
TEST(ErrorCatalogue, PluginRegistrationThrows) { expectEntry("PluginRegistrationThrows"); }
TEST(ErrorCatalogue, SetPathNamesNoElement) { expectEntry("SetPathNamesNoElement"); }
TEST(ErrorCatalogue, SceneSetNamesNoElement) { expectEntry("SceneSetNamesNoElement"); }
TEST(ErrorCatalogue, SweepUnknownGenerator) { expectEntry("SweepUnknownGenerator"); }

// ---- the catalogue against docs/errors.md ----

TEST(ErrorCatalogueDocument, EveryEntryHasItsTest) {
    const std::vector<std::string> tests = testNamesOfSuite("ErrorCatalogue");
    for (const Entry& e : catalogue()) EXPECT_NE(std::find(tests.begin(), tests.end(), e.name), tests.end()) << "no TEST for " << e.name;
    EXPECT_EQ(tests.size(), catalogue().size());
}

TEST(ErrorCatalogueDocument, ListsAtLeast25EntriesEachWithItsTest) {
    const std::map<std::string, std::string> sections = documentedEntries(errorsDocument());
    EXPECT_GE(sections.size(), 25u);
    EXPECT_EQ(sections.size(), catalogue().size());
    for (const auto& [name, section] : sections) {
        bool known = false;
        for (const Entry& e : catalogue()) known = known || e.name == name;
        EXPECT_TRUE(known) << "docs/errors.md documents ErrorCatalogue." << name << ", which no test checks";
    }
}

TEST(ErrorCatalogueDocument, EveryEntryShowsItsInputCommandAndMessage) {
    const std::string doc = errorsDocument();
    const std::map<std::string, std::string> sections = documentedEntries(doc);
    for (const Entry& e : catalogue()) {
        const auto it = sections.find(e.name);
        if (it == sections.end()) {
            ADD_FAILURE() << "docs/errors.md has no section with Test: `ErrorCatalogue." << e.name << "`";
            continue;
        }
        EXPECT_NE(it->second.find("$ soro " + command(e) + "\n" + printedLine(e) + "\n"), std::string::npos)
            << e.name << ": the section should show\n$ soro " << command(e) << "\n" << printedLine(e);
        for (const std::string& text : e.shown) EXPECT_NE(doc.find(text), std::string::npos) << e.name << ": docs/errors.md should show\n" << text;
    }
}

TEST(ErrorCatalogueDocument, EveryQuotedMessageIsAsserted) {
    // Every diagnostic line in the code blocks of docs/errors.md is the line of a catalogue entry.
    std::vector<std::string> asserted;
    for (const Entry& e : catalogue()) asserted.push_back(printedLine(e));
    const std::string doc = errorsDocument();
    int quoted = 0;
    bool inCode = false;
    size_t start = 0;
    while (start < doc.size()) {
        size_t end = doc.find('\n', start);
        if (end == std::string::npos) end = doc.size();
        const std::string line = doc.substr(start, end - start);
        if (line.rfind("```", 0) == 0) inCode = !inCode;
        if (inCode && line.find(": error: ") != std::string::npos) {
            ++quoted;
            EXPECT_NE(std::find(asserted.begin(), asserted.end(), line), asserted.end()) << "quoted but asserted by no test: " << line;
        }
        start = end + 1;
    }
    EXPECT_GE(quoted, static_cast<int>(catalogue().size()));
}
