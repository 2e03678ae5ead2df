#pragma once
#include "core/Registry.h"

namespace soro {
// The softbody module: the nodes, topology, force fields, masses, loads and boundary conditions
// of tetrahedral soft bodies (SOFA's names).
void registerSoftBodyComponents(Registry& registry);
}
