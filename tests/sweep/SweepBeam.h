#pragma once
// The scene and sweep files of the sweep tests: the constraint tests' cable beam (100 x 10 x 10 mm,
// linear FEM (method small), quasi-static) with three two-sided cables, each shortened within [-d, d] (d =
// 0.001 mm: small enough that the tip moves affinely with the shortenings, to about 4e-4 of its
// motion; at 0.005 mm the cables' geometric nonlinearity reaches 2e-3), along
// the top (z = 9), one side (y = 9) and the bottom (z = 1), the tip effector, and a closed-loop
// controller in displacement mode (Eq. 23, mu = 0.5) on the model itself.
#include "../constraint/CableBeam.h"

#include <filesystem>
#include <string>

namespace soro::test {

constexpr double kSweepBeamRange = 0.001;  // mm, d
constexpr double kSweepBeamMu = 0.5;

inline std::string sweepBeamCable(const std::string& extra = "") {
    const std::string d = "0.001";
    return "value=\"0\" minForce=\"-1e9\" maxPositiveDisp=\"" + d + "\" maxNegativeDisp=\"" + d + "\" " + extra;
}

// Writes the beam scene into `dir` (beam.xml; without the controller: beam_open.xml) and returns
// its path.
inline std::filesystem::path writeSweepBeamScene(const std::filesystem::path& dir, bool withController = true) {
    const std::string controller = withController ? R"(<EffectorGoal name="goal" position="100 5 5"/>
        <ObserverClosedLoopController name="controller" mu="0.5" mode="displacement" goal="@goal"/>)"
                                                  : "";
    const std::string xml = cableBeamScene("small",
                                           {{"North", "north", "50 5 9  99 5 9", "-10 5 9", sweepBeamCable()},
                                            {"East", "east", "50 9 5  99 9 5", "-10 9 5", sweepBeamCable()},
                                            {"Bottom", "bottom", "50 5 1  99 5 1", "-10 5 1", sweepBeamCable()}},
                                           "<StaticSolver/>", controller);
    const std::filesystem::path path = dir / (withController ? "beam.xml" : "beam_open.xml");
    writeFile(path, xml);
    return path;
}

// A sweep of the beam: `parameters`, `sets` and `metrics` are element lines; `attributes` goes
// into <Sweep>.
inline std::string sweepXml(const std::string& attributes, const std::string& body) {
    return "<?xml version=\"1.0\"?>\n<Sweep scene=\"beam.xml\" " + attributes + ">\n" + body + "</Sweep>\n";
}

}  // namespace soro::test
