#pragma once
// Writes the state of the components of its node (and the nodes below) as CSV, one row per
// sample or every N samples:
//   time,<body>.x,<body>.y,<body>.z,<body>.qw,...,<body>.wz[,energy.kinetic,energy.potential,energy.total]
// Positions in mm, orientations as unit quaternions (w x y z) of World-from-body, velocities in
// mm/s, angular velocities in rad/s, energies in kg.mm^2/s^2 (= nJ). Columns are named after the
// component, or after its path when the name is not unique in the scene. Numbers are written with
// 17 significant digits, so they read back exactly. Each row is written whole and flushed.
#include "core/Component.h"

namespace soro {

class WriteState : public Component {
public:
    Attr<std::string> filename{this, "filename", "state.csv", "", "Output file, relative to the run's output directory"};
    Attr<int> every{this, "every", 1, "samples", "Write one row every N samples (the initial state is always written)",
                    Check().atLeast(1)};
    Attr<bool> energy{this, "energy", false, "", "Add kinetic, potential and total energy of the multibody system"};

    std::unique_ptr<SampleTask> makeSampleTask(const RunContext& context) const override;
};

}  // namespace soro
