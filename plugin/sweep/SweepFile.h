#pragma once
// A design sweep (docs/sweeps.md): a base scene, design parameters, the attribute values they give,
// a generator of variants and the metrics to compute. Sweep files are XML in the scene vocabulary:
//
//   <Sweep scene="diamond_design.xml" generator="grid" seed="1">
//       <Parameter name="height" min="50" max="100" count="6"/>          (levels: min..max)
//       <Parameter name="radius" values="10 20 30"/>                     (levels: listed)
//       <Parameter name="pull" path="Diamond/North/north.pullPoint" values="0 15 -35; 0 25 -35"/>
//       <Set path="Diamond/North/points.position" value="0 {90 * (118 - height) / 73} {height}"/>
//       <Workspace samples="60" nearSingular="0.01" step="4"/>
//       <Accuracy controller="Diamond/controller" targets="5" samples="40" tolerance="0.1"/>
//       <Rank metric="workspace_volume" order="max" top="5"/>
//   </Sweep>
//
// Parameter: a design variable. `path` sets that attribute to the value directly; numeric values
// are also variables of the Set expressions (sweep/Expression.h). Levels: `values` (numbers
// separated by spaces, or any texts separated by ';') or `min`, `max`, `count` (evenly spaced).
// Set: an attribute path (as `soro run --set`) and a value template with {expressions}.
// Generators: grid (every combination of the levels, the last parameter varying fastest), list
// (<Variant height="60" radius="10"/> children, one per variant), random (`count` variants, each
// parameter uniform in [min, max], or one of its values), latin (Latin hypercube: `count`
// variants, each parameter's range cut in `count` strata, each stratum used once).
// Errors: SceneError with the sweep file's line and column (readSweepFile, makeVariants).
#include "core/Scene.h"
#include "core/SourceLocation.h"
#include "sweep/Expression.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace soro::sweep {

struct Parameter {
    std::string name;
    std::string path;                 // an attribute set to the value ("" if none)
    std::vector<std::string> values;  // listed levels (texts)
    std::optional<double> min, max;   // or a range
    int count = 0;                    // levels of a range in a grid
    SourceLocation location;
    SourceLocation pathLocation;      // of the path attribute
};

struct Assignment {
    std::string path;
    std::string valueTemplate;
    SourceLocation location;       // of the element
    SourceLocation valueLocation;  // of the value attribute (expression errors point into it)
    SourceLocation pathLocation;   // of the path attribute
};

struct WorkspaceSettings {
    bool enabled = false;
    int samples = 100;          // seeded cable displacements, each solved quasi-statically
    double nearSingular = 0.01; // a sample is near-singular when the smallest singular value of J (mm/mm) is below this
    double step = 0;            // mm: largest change of a cable per solve on the way to a draw (0: the actuators' maxDispVariation)
};

struct AccuracySettings {
    bool enabled = false;
    std::string controller;  // path of the controller in the scene
    int targets = 5;         // from the nominal workspace
    int samples = 50;        // control samples per target at most
    double tolerance = 0.1;  // mm: converged when the error is at most this
};

struct RankSettings {
    std::string metric;      // "" : no ranking
    bool maximize = true;
    int top = 5;
};

// The most variants one sweep may have (a random or latin `count`, a grid's product of levels):
// 100,000 variants of a robot that takes seconds each are already days of computing; a larger
// number is a typo, refused before anything is generated.
constexpr int kMaxVariants = 100000;

struct SweepFile {
    std::string file;         // the sweep file
    SourceLocation location;  // of <Sweep>
    std::string scene;        // the base scene (absolute or relative to the working directory)
    std::string solver;       // the ConstraintSolver's path ("" : the scene's only one)
    std::string generator = "grid";
    int count = 0;            // random, latin
    std::uint64_t seed = 1;
    std::vector<Parameter> parameters;
    std::vector<Assignment> assignments;
    std::vector<std::vector<std::string>> listed;  // list: the values of each variant, in parameter order
    std::vector<SourceLocation> listedLocations;
    WorkspaceSettings workspace;
    AccuracySettings accuracy;
    RankSettings rank;
};

struct Variant {
    int index = 0;
    std::vector<std::string> values;  // one per parameter, as written in the results
    std::vector<AttributeOverride> overrides;
};

// Reads and checks a sweep file (not yet its variants). Throws SceneError.
SweepFile readSweepFile(const std::string& path);
// The same for a sweep file's text (`virtualPath` places it: the scene is relative to it).
SweepFile readSweepText(const std::string& text, const std::string& virtualPath);
// The same for an XML tree already read.
SweepFile readSweep(const ElementDesc& root, const std::string& path);

// Every variant of the sweep, numbered from 0, with its attribute overrides (the Set templates
// expanded). Throws SceneError at the Parameter or Set that fails (an expression error names the
// variant).
std::vector<Variant> makeVariants(const SweepFile& sweep);

// The parameter values of a variant as variables (the numeric ones).
Variables getVariables(const SweepFile& sweep, const Variant& variant);

}  // namespace soro::sweep
