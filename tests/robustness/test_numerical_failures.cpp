// Numerical failures stop a run cleanly (docs/errors.md, "Numerical failures"): one test per
// failure class, each a small scene run through the soro command that provokes it. Each asserts
// exit code 1 and a message naming the sample, its time, the component and the cause; that the
// last good state (the sample before) was written, in the format of the scene's outputs, and
// parses (node count, finite values, the sample's own values); and that every output written so
// far is complete (the .pvd a closed collection of whole .vtu files, every CSV row with the
// header's columns, every JSONL line a JSON object). SIGTERM and SIGINT on `soro run` close the
// outputs the same way. docs/errors.md is checked against the tests at the end.
#include "../constraint/CableBeam.h"
#include "../control/ControlBeam.h"
#include "../io/IoTestUtil.h"

#include "mesh/MeshReader.h"

#include <nlohmann/json.hpp>
#include <pugixml.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <set>
#include <sstream>
#include <thread>

using namespace soro;
using namespace soro::test;
namespace fs = std::filesystem;

extern char** environ;

namespace {

// ---- the message ----

// "soro: error: sample K (t = T s): CAUSE; last good state (sample J, t = U s) written to F1, F2"
struct Failure {
    long sample = -1;
    double time = NAN;
    std::string cause;
    long lastGood = -1;
    double lastGoodTime = NAN;
    std::vector<std::string> files;
};

Failure parseFailure(const std::string& output) {
    Failure f;
    const std::string start = "soro: error: sample ";
    const size_t at = output.find(start);
    EXPECT_NE(at, std::string::npos) << output;
    if (at == std::string::npos) return f;
    const std::string line = output.substr(at, output.find('\n', at) - at);
    std::istringstream head(line.substr(start.size()));
    std::string word;
    head >> f.sample >> word >> word >> f.time;  // "K (t = T"
    const size_t causeAt = line.find(" s): ");
    const size_t goodAt = line.rfind("; last good state (sample ");
    EXPECT_NE(causeAt, std::string::npos) << line;
    EXPECT_NE(goodAt, std::string::npos) << line;
    if (causeAt == std::string::npos || goodAt == std::string::npos) return f;
    f.cause = line.substr(causeAt + 5, goodAt - causeAt - 5);
    std::istringstream good(line.substr(goodAt + std::string("; last good state (sample ").size()));
    good >> f.lastGood >> word >> word >> word >> f.lastGoodTime;  // "J, t = U"
    const std::string written = " s) written to ";
    const size_t filesAt = line.find(written, goodAt);
    EXPECT_NE(filesAt, std::string::npos) << line;
    if (filesAt == std::string::npos) return f;
    std::string list = line.substr(filesAt + written.size());
    for (size_t from = 0; from <= list.size();) {
        const size_t comma = list.find(", ", from);
        f.files.push_back(list.substr(from, comma == std::string::npos ? std::string::npos : comma - from));
        if (comma == std::string::npos) break;
        from = comma + 2;
    }
    return f;
}

// The failure at `sample` (dt = 0.01 s) of `component`, with `cause` in its text, the last good
// state at the sample before.
Failure expectFailure(const CommandResult& r, long sample, const std::string& component, const std::string& cause) {
    EXPECT_EQ(r.exitCode, 1) << r.output;
    Failure f = parseFailure(r.output);
    EXPECT_EQ(f.sample, sample) << r.output;
    EXPECT_NEAR(f.time, 0.01 * static_cast<double>(sample), 1e-12) << r.output;
    EXPECT_EQ(f.cause.rfind(component + ": ", 0), 0u) << "the cause should start with the component: " << f.cause;
    EXPECT_NE(f.cause.find(cause), std::string::npos) << "expected '" << cause << "' in: " << f.cause;
    EXPECT_EQ(f.lastGood, sample - 1) << r.output;
    EXPECT_NEAR(f.lastGoodTime, 0.01 * static_cast<double>(sample - 1), 1e-12) << r.output;
    return f;
}

// ---- the files ----

// "sample,time,node,..." rows: each with the header's columns, the file ending with a newline.
std::vector<std::vector<std::string>> readCompleteCsv(const fs::path& path) {
    const std::string text = readFile(path);
    EXPECT_FALSE(text.empty()) << path;
    EXPECT_EQ(text.back(), '\n') << path << " ends with a cut row";
    std::vector<std::vector<std::string>> rows;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
        std::vector<std::string> cells;
        std::istringstream row(line);
        for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
        if (!rows.empty()) EXPECT_EQ(cells.size(), rows.front().size()) << path << ": row " << rows.size() << ": " << line;
        rows.push_back(cells);
    }
    EXPECT_GE(rows.size(), 1u) << path;
    return rows;
}

// Every number of a CSV's rows (the header skipped) is finite.
void expectFiniteCsv(const std::vector<std::vector<std::string>>& rows, const fs::path& path) {
    for (size_t r = 1; r < rows.size(); ++r)
        for (const std::string& cell : rows[r]) EXPECT_TRUE(std::isfinite(std::stod(cell))) << path << ": row " << r << ": " << cell;
}

// The values of a .vtu's DataArray named `name` (nullptr: the points).
std::vector<double> readDataArray(const fs::path& vtu, const char* name) {
    pugi::xml_document doc;
    EXPECT_TRUE(doc.load_file(vtu.string().c_str())) << vtu;
    pugi::xml_node array = name ? doc.select_node(("//DataArray[@Name='" + std::string(name) + "']").c_str()).node()
                                : doc.select_node("//Points/DataArray").node();
    EXPECT_TRUE(array) << (name ? name : "Points") << " in " << vtu;
    std::istringstream in(array.text().get());
    std::vector<double> values;
    for (std::string v; in >> v;) values.push_back(std::stod(v));
    return values;
}

// A .vtu that soro's mesh reader reads with `nodes` nodes, every point and point-data value finite.
void expectCompleteVtu(const fs::path& vtu, size_t nodes) {
    SCOPED_TRACE(vtu.string());
    ASSERT_TRUE(fs::exists(vtu));
    const std::string text = readFile(vtu);
    EXPECT_EQ(text.substr(text.size() - 11), "</VTKFile>\n");
    EXPECT_EQ(mesh::readMesh(vtu.string()).points.size(), nodes);
    for (const char* name : {static_cast<const char*>(nullptr), "displacement"}) {
        const std::vector<double> values = readDataArray(vtu, name);
        EXPECT_EQ(values.size(), 3 * nodes);
        for (double v : values) EXPECT_TRUE(std::isfinite(v));
    }
}

// A .pvd that is a closed collection of the samples first..last, each file complete.
void expectCompleteCollection(const fs::path& pvd, long first, long last, size_t nodes) {
    SCOPED_TRACE(pvd.string());
    const std::string text = readFile(pvd);
    ASSERT_GE(text.size(), 11u);
    EXPECT_EQ(text.substr(text.size() - 11), "</VTKFile>\n");
    pugi::xml_document doc;
    ASSERT_TRUE(doc.load_string(text.c_str()));
    std::vector<std::string> files;
    for (pugi::xml_node d : doc.child("VTKFile").child("Collection").children("DataSet")) files.push_back(d.attribute("file").as_string());
    ASSERT_EQ(static_cast<long>(files.size()), last - first + 1);
    for (const std::string& file : files) expectCompleteVtu(pvd.parent_path() / file, nodes);
    for (const auto& entry : fs::directory_iterator(pvd.parent_path())) EXPECT_NE(entry.path().extension(), ".tmp") << entry.path();
}

// JSON Lines: every line a whole JSON object with its sample; returns the samples.
std::vector<long> readCompleteJsonLines(const fs::path& path) {
    const std::string text = readFile(path);
    EXPECT_TRUE(text.empty() || text.back() == '\n') << path << " ends with a cut line";
    std::vector<long> samples;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
        nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
        EXPECT_FALSE(j.is_discarded()) << path << ": " << line.substr(0, 80);
        if (!j.is_discarded()) samples.push_back(j.at("sample").get<long>());
    }
    return samples;
}

// The rows of a soft-body WriteState file for one sample (column 0), as node,x,y,z.
std::vector<std::vector<std::string>> rowsOfSample(const std::vector<std::vector<std::string>>& rows, long sample) {
    std::vector<std::vector<std::string>> out;
    for (size_t r = 1; r < rows.size(); ++r)
        if (std::stol(rows[r][0]) == sample) out.push_back(rows[r]);
    return out;
}

// ---- the scenes ----

// Runs `xml` (written as DIR/scene.xml) with the soro command for `samples` samples into DIR/out.
CommandResult runScene(const fs::path& dir, const std::string& xml, long samples) {
    writeFile(dir / "scene.xml", xml);
    return runSoro("run " + (dir / "scene.xml").string() + " --samples " + std::to_string(samples) + " --quiet --output " +
                   (dir / "out").string());
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
}

// The output beam of tests/io (40 x 10 x 10 mm, 4 x 1 x 1 cells: 20 nodes; dynamic, clamped,
// tip load) with another force-field method, tip load and solver, and `outputs`.
const size_t kBeamNodes = 20;
std::string outputBeam(const fs::path& dir, const std::string& method, const std::string& tipLoad, const std::string& solver,
                       const std::string& outputs) {
    std::string xml = beamScene(writeBeamMesh(dir), outputs);
    xml = replaced(xml, R"(method="large")", femMethodAttributes(method));  // "large/energy" too
    xml = replaced(xml, R"(totalForce="0 0 -1")", tipLoad);
    return replaced(xml, "<EulerImplicitSolver/>", solver);
}

const std::string kBeamOutputs = R"(        <VTKExporter name="vtk" filename="beam" fields="displacement velocity"/>
        <WriteState name="state" filename="state.csv" every="2"/>)";

// The outputs of a beam run that failed at `sample`: the .pvd of samples 0..sample-1, the CSV rows
// of the even samples before it, and the last good state in both formats (the .vtu equal to
// that sample's own file, the CSV rows those of its sample).
void expectBeamOutputs(const fs::path& out, const Failure& f) {
    expectCompleteCollection(out / "beam.pvd", 0, f.lastGood, kBeamNodes);
    const auto rows = readCompleteCsv(out / "state.csv");
    expectFiniteCsv(rows, out / "state.csv");
    EXPECT_EQ(rows.size() - 1, kBeamNodes * static_cast<size_t>(f.lastGood / 2 + 1));
    // The last good state: in the message, written in both formats, equal to that sample's own.
    const std::set<std::string> files(f.files.begin(), f.files.end());
    EXPECT_EQ(files, (std::set<std::string>{(out / "beam_last_good.vtu").string(), (out / "state_last_good.csv").string()}));
    expectCompleteVtu(out / "beam_last_good.vtu", kBeamNodes);
    char own[32];
    std::snprintf(own, sizeof own, "beam_%06ld.vtu", f.lastGood);
    EXPECT_EQ(readFile(out / "beam_last_good.vtu"), readFile(out / own));
    const auto good = readCompleteCsv(out / "state_last_good.csv");
    expectFiniteCsv(good, out / "state_last_good.csv");
    EXPECT_EQ(good.front(), rows.front());
    EXPECT_EQ(rowsOfSample(good, f.lastGood).size(), kBeamNodes);
    EXPECT_EQ(good.size() - 1, kBeamNodes);
    if (f.lastGood % 2 == 0) EXPECT_EQ(rowsOfSample(good, f.lastGood), rowsOfSample(rows, f.lastGood));
    // Its positions are those of the .vtu.
    const std::vector<double> points = readDataArray(out / "beam_last_good.vtu", nullptr);
    for (size_t i = 0; i < kBeamNodes; ++i)
        for (int a = 0; a < 3; ++a) EXPECT_EQ(std::stod(good[1 + i][3 + a]), points[3 * i + a]);
}

// ---- a test process's helpers for the signal tests ----

// Starts the soro command with `arguments`, its stdout and stderr into `log`.
pid_t startSoro(const std::vector<std::string>& arguments, const fs::path& log) {
    const std::string program = std::string(SORO_BINARY_DIR) + "/bin/soro";
    std::vector<std::string> args{program};
    args.insert(args.end(), arguments.begin(), arguments.end());
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    pid_t pid = -1;
    EXPECT_EQ(posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&actions);
    return pid;
}

// Stops `soro run` on a long dynamic beam with `signal` once its CSV has rows of a few samples:
// exit code 1, the stop reported, the outputs complete.
void expectStoppedCleanly(int signal, const std::string& name, const std::string& signalName) {
    const fs::path dir = freshDirectory(name);
    writeFile(dir / "scene.xml", beamScene(writeBeamMesh(dir), R"(        <VTKExporter filename="beam" every="5"/>
        <WriteState filename="state.csv"/>)"));
    const fs::path out = dir / "out", csv = out / "state.csv";
    const pid_t pid = startSoro({"run", (dir / "scene.xml").string(), "--samples", "100000000", "--output", out.string()}, dir / "log.txt");
    ASSERT_GT(pid, 0);
    // Until the CSV holds the rows of 4 samples (a guard of 60 s, not a timing requirement).
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    for (;;) {
        const std::string text = readFile(csv);
        if (std::count(text.begin(), text.end(), '\n') >= 1 + 4 * static_cast<long>(kBeamNodes)) break;
        if (std::chrono::steady_clock::now() > deadline || ::waitpid(pid, nullptr, WNOHANG) == pid) {
            ::kill(pid, SIGKILL);
            FAIL() << "soro run wrote no rows: " << readFile(dir / "log.txt");
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ASSERT_EQ(::kill(pid, signal), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    const std::string log = readFile(dir / "log.txt");
    ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0) << ": " << log;
    EXPECT_EQ(WEXITSTATUS(status), 1) << log;
    EXPECT_NE(log.find("soro: stopped by " + signalName + " at sample "), std::string::npos) << log;
    EXPECT_NE(log.find("; outputs closed"), std::string::npos) << log;
    // Whole rows of whole samples, the collection closed with the samples 0, 5, ... written.
    const auto rows = readCompleteCsv(csv);
    expectFiniteCsv(rows, csv);
    EXPECT_EQ((rows.size() - 1) % kBeamNodes, 0u);
    const long last = std::stol(rows.back()[0]);
    EXPECT_EQ(rows.size() - 1, kBeamNodes * static_cast<size_t>(last + 1));
    EXPECT_NE(log.find("at sample " + std::to_string(last) + " (t = "), std::string::npos) << log;
    expectCompleteCollection(out / "beam.pvd", 0, last / 5, kBeamNodes);
}

}  // namespace

// ---- one test per failure class ----

TEST(Robustness, NewtonNotConverging) {
    // Two Newton iterations per load piece and a budget of three pieces cannot reach the
    // equilibrium of a corotational beam under its tip load: the first sample fails, the initial
    // state is the last good one.
    const fs::path dir = freshDirectory("robustness-newton");
    const CommandResult r = runScene(
        dir, outputBeam(dir, "large", R"(totalForce="0 0 -100")", R"(<StaticSolver name="solver" newton_iterations="2" maxLoadPieces="3"/>)", kBeamOutputs),
        5);
    const Failure f = expectFailure(r, 1, "StaticSolver 'solver'", "Newton did not converge: the load reached ");
    EXPECT_NE(f.cause.find(" after 3 pieces ("), std::string::npos) << f.cause;
    EXPECT_NE(f.cause.find("not converged in 2 iterations (residual history, mN: "), std::string::npos) << f.cause;
    expectBeamOutputs(dir / "out", f);
}

TEST(Robustness, ConstrainedNewtonNotConverging) {
    // The cable beam's north cable shortened by 2 mm per sample on the corotational beam, with one
    // Newton iteration per sample and no continuation: the first pull fails. Its ConstraintMonitor
    // lines so far stay whole.
    const fs::path dir = freshDirectory("robustness-constrained-newton");
    std::string xml = cableBeam("large", R"(value="10" maxDispVariation="2")", R"(value="0" minForce="-1e9")", "<StaticSolver/>",
                                R"(<ConstraintMonitor filename="constraints.jsonl"/>
        <VTKExporter filename="beam"/>)");
    xml = replaced(xml, R"(<ConstraintSolver name="constraints"/>)",
                   R"(<ConstraintSolver name="constraints" newtonIterations="1" continuationPieces="1"/>)");
    const CommandResult r = runScene(dir, xml, 5);
    const Failure f = expectFailure(r, 1, "ConstraintSolver 'constraints'", "the constrained Newton iterations did not converge at sample 1");
    EXPECT_EQ(readCompleteJsonLines(dir / "out" / "constraints.jsonl"), (std::vector<long>{0}));
    expectCompleteCollection(dir / "out" / "beam.pvd", 0, 0, 99);
    EXPECT_EQ(f.files, (std::vector<std::string>{(dir / "out" / "beam_last_good.vtu").string()}));
    expectCompleteVtu(dir / "out" / "beam_last_good.vtu", 99);
}

TEST(Robustness, NonFiniteState) {
    // Tip forces at the largest double overflow the implicit step: infinite then NaN positions.
    const fs::path dir = freshDirectory("robustness-nan");
    const CommandResult r = runScene(
        dir, outputBeam(dir, "small", R"(forces="0 0 -1.7e308")", R"(<EulerImplicitSolver name="solver"/>)", kBeamOutputs),
        5);
    const Failure f = expectFailure(r, 1, "EulerImplicitSolver 'solver'", "the solved state of MechanicalObject 'dofs' is not finite: position of node ");
    expectBeamOutputs(dir / "out", f);
}

TEST(Robustness, ElementInvertedDuringTheRun) {
    // A tip load far beyond what the linear beam can carry: after two samples of growing
    // deflection, the third inverts a tetrahedron at the clamp.
    const fs::path dir = freshDirectory("robustness-inverted");
    const CommandResult r = runScene(dir, outputBeam(dir, "small", R"(totalForce="0 0 -3e4")", R"(<EulerImplicitSolver name="solver"/>)", kBeamOutputs), 10);
    const Failure f = expectFailure(r, 3, "EulerImplicitSolver 'solver'", "of MechanicalObject 'dofs' is inverted in the solved state (det F = -");
    EXPECT_NE(f.cause.find("tetrahedron "), std::string::npos) << f.cause;
    expectBeamOutputs(dir / "out", f);
}

// One tetrahedron (nodes 0-3, 0-2 fixed) and node 4 in no tetrahedron, both loaded, with `mass`
// and `solver`; WriteState at the end.
std::string orphanNodeScene(const std::string& mass, const std::string& solver) {
    return R"(<Node name="root" gravity="0 0 0" dt="0.01">
    <Node name="Body">
        <MeshTopology name="topology" position="0 0 0  10 0 0  0 10 0  0 0 10  20 20 20" tetrahedra="0 1 2 3"/>
        <MechanicalObject name="dofs" src="@topology"/>
        <TetrahedronFEMForceField youngModulus="150" poissonRatio="0.45"/>
        )" + mass + R"(
        <FixedConstraint indices="0 1 2"/>
        <ConstantForceField indices="3 4" totalForce="0 0 -1"/>
        )" + solver + R"(
        <WriteState name="state" filename="state.csv" at="end"/>
    </Node>
</Node>
)";
}

TEST(Robustness, SingularSystemMatrix) {
    // A node in no tetrahedron, loaded and not fixed: a zero pivot in the static tangent.
    const fs::path dir = freshDirectory("robustness-singular");
    const CommandResult r = runScene(dir, orphanNodeScene("", "<StaticSolver name=\"solver\"/>"), 5);
    const Failure f = expectFailure(r, 1, "StaticSolver 'solver'",
                                    "the tangent stiffness is not positive definite at Newton iteration 1 (CholmodSolver: matrix not positive "
                                    "definite: pivot of column 12 (node 4, component x) is not positive");
    EXPECT_NE(f.cause.find("node 4 belongs to no tetrahedron and is not fixed"), std::string::npos) << f.cause;
    // at="end": the file itself holds the last good state (the rest positions).
    const fs::path csv = dir / "out" / "state.csv";
    EXPECT_EQ(f.files, (std::vector<std::string>{csv.string()}));
    EXPECT_EQ(readFile(csv), "node,x,y,z,ux,uy,uz\n0,0,0,0,0,0,0\n1,10,0,0,0,0,0\n2,0,10,0,0,0,0\n3,0,0,10,0,0,0\n4,20,20,20,0,0,0\n");
}

TEST(Robustness, SingularImplicitSystemMatrix) {
    // A node in no tetrahedron and without mass (MeshMatrixMass), loaded and not fixed: a zero
    // pivot in the implicit Euler matrix, with the exact tangent and with the positive one.
    const fs::path dir = freshDirectory("robustness-singular-implicit");
    const CommandResult r =
        runScene(dir, orphanNodeScene(R"(<MeshMatrixMass massDensity="1e-6" lumping="true"/>)", R"(<EulerImplicitSolver name="solver"/>)"), 5);
    expectFailure(r, 1, "EulerImplicitSolver 'solver'",
                  "the implicit Euler system matrix is not positive definite (CholmodSolver: matrix not positive definite: pivot of column 12 "
                  "(node 4, component x) is not positive");
}

TEST(Robustness, RankDeficientActuatorCompliance) {
    // Two displacement-driven cables along the same path (tests/constraint): W_aa is singular at
    // the first solve. The ConstraintMonitor's line of the initial sample stays whole.
    const fs::path dir = freshDirectory("robustness-waa");
    const std::string xml = cableBeamScene("small",
                                           {{"North", "north", "50 5 9  99 5 9", "-10 5 9", R"(value="0.2")"},
                                            {"Twin", "twin", "50 5 9  99 5 9", "-10 5 9", R"(value="0.1")"}},
                                           "<StaticSolver/>", R"(<ConstraintMonitor filename="constraints.jsonl"/>
        <VTKExporter filename="beam"/>
        <WriteState filename="state.csv"/>)");
    const CommandResult r = runScene(dir, xml, 5);
    const Failure f = expectFailure(r, 1, "ConstraintSolver 'constraints'", "W_aa is singular at sample 1");
    EXPECT_NE(f.cause.find("the rows of CableConstraint 'north', CableConstraint 'twin' are linearly dependent"), std::string::npos) << f.cause;
    const fs::path out = dir / "out";
    EXPECT_EQ(readCompleteJsonLines(out / "constraints.jsonl"), (std::vector<long>{0}));
    expectCompleteCollection(out / "beam.pvd", 0, 0, 99);
    const auto rows = readCompleteCsv(out / "state.csv");
    EXPECT_EQ(rows.size(), 1u + 99u);
    EXPECT_EQ(f.files.size(), 2u);
    expectCompleteVtu(out / "beam_last_good.vtu", 99);
    EXPECT_EQ(readCompleteCsv(out / "state_last_good.csv"), rows);  // every=1: the same sample 0
}

TEST(Robustness, ControllerReturningNaN) {
    // A controller plugin whose law returns NaN at control sample 3 (tests/robustness/NaNController.cpp).
    const fs::path dir = freshDirectory("robustness-controller");
    const std::string controller = std::string(R"(<RequiredPlugin name="nan" path=")") + SORO_NAN_CONTROLLER + R"("/>
        <NaNController name="controller" nanAtSample="3" force="5"/>
        <ControllerMonitor name="monitor" filename="control.csv"/>
        <VTKExporter filename="beam"/>)";
    const CommandResult r = runScene(dir, controlBeam(threeCables(), controller, ""), 10);
    const Failure f = expectFailure(r, 3, "NaNController 'controller'",
                                    "the control law returned a non-finite force command for CableActuator 'a' (nan mN)");
    const fs::path out = dir / "out";
    // The monitor's rows of samples 0-2, whole; the collection of the same samples; the last good state.
    const auto rows = readCompleteCsv(out / "control.csv");
    ASSERT_EQ(rows.size(), 4u);
    for (long k = 0; k < 3; ++k) EXPECT_EQ(std::stol(rows[static_cast<size_t>(k) + 1][0]), k);
    expectFiniteCsv(rows, out / "control.csv");
    expectCompleteCollection(out / "beam.pvd", 0, 2, 99);
    EXPECT_EQ(f.files, (std::vector<std::string>{(out / "beam_last_good.vtu").string()}));
    EXPECT_EQ(readFile(out / "beam_last_good.vtu"), readFile(out / "beam_000002.vtu"));
}

TEST(Robustness, LastGoodStateWithoutOutputs) {
    // The inverting beam of ElementInvertedDuringTheRun without outputs, beside a rigid pendulum:
    // the fallback writes last_good_state.vtu (the beam at the sample before the failure, with
    // positions and velocities) and last_good_state.csv (the pendulum, WriteState's rigid format).
    const fs::path dir = freshDirectory("robustness-fallback");
    std::string xml = outputBeam(dir, "small", R"(totalForce="0 0 -3e4")", R"(<EulerImplicitSolver name="solver"/>)", "");
    xml = replaced(xml, R"(<Node name="Beam">)", R"(<Node name="Arm">
        <RigidBody name="bob" mass="1" inertia="0 0 0" position="0 0 -500"/>
        <PinJoint name="hinge" child="@bob" location="0 0 500" axis="0 1 0" angle="30"/>
    </Node>
    <Node name="Beam">)");
    const CommandResult r = runScene(dir, replaced(xml, R"(gravity="0 0 0")", R"(gravity="0 0 -9810")"), 10);
    const Failure f = expectFailure(r, 3, "EulerImplicitSolver 'solver'", "is inverted in the solved state");
    const fs::path file = dir / "out" / "last_good_state.vtu", rigid = dir / "out" / "last_good_state.csv";
    EXPECT_EQ(f.files, (std::vector<std::string>{file.string(), rigid.string()}));
    expectCompleteVtu(file, kBeamNodes);
    const std::vector<double> v = readDataArray(file, "velocity");
    EXPECT_EQ(v.size(), 3 * kBeamNodes);
    EXPECT_GT(*std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end()), 0.0);  // moving at sample 2
    const auto rows = readCompleteCsv(rigid);
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[0][0], "time");
    EXPECT_EQ(rows[0][1], "bob.x");
    expectFiniteCsv(rows, rigid);
    EXPECT_NEAR(std::stod(rows[1][0]), 0.02, 1e-12);
}

// ---- signals ----

TEST(Robustness, SigtermClosesTheOutputs) { expectStoppedCleanly(SIGTERM, "robustness-sigterm", "SIGTERM"); }
TEST(Robustness, SigintClosesTheOutputs) { expectStoppedCleanly(SIGINT, "robustness-sigint", "SIGINT"); }

// ---- docs/errors.md ----

TEST(RobustnessDocument, EveryFailureClassIsDocumentedWithItsTest) {
    // The "Numerical failures" section names a test of this file for each class ("Test:
    // `Robustness.Name`", or "Tests: ..." with several), and every Robustness test is named there.
    const std::string doc = readFile(fs::path(SORO_SOURCE_DIR) / "docs" / "errors.md");
    const size_t start = doc.find("\n## Numerical failures");
    ASSERT_NE(start, std::string::npos) << "docs/errors.md has no section '## Numerical failures'";
    const size_t end = doc.find("\n## ", start + 1);
    const std::string section = doc.substr(start, end == std::string::npos ? std::string::npos : end - start);
    std::set<std::string> documented;
    const std::string marker = "`Robustness.";
    for (size_t at = section.find(marker); at != std::string::npos; at = section.find(marker, at + 1)) {
        const size_t from = at + marker.size();
        documented.insert(section.substr(from, section.find('`', from) - from));
    }
    const std::vector<std::string> names = testNamesOfSuite("Robustness");
    EXPECT_EQ(documented, std::set<std::string>(names.begin(), names.end()));
}
