#include "control/EffectorGoal.h"

namespace soro {

void EffectorGoal::init(Scene&) {
    if (position.get().empty()) fail(position, "expected at least one position (x y z, mm)");
}

}  // namespace soro
