#pragma once
#include "core/Registry.h"

namespace soro {
// The multibody module: rigid bodies, joints and forces hosted by Simbody.
void registerMultibodyComponents(Registry& registry);
}
