#pragma once
#include "core/Registry.h"

namespace soro {
// The core module: components of the scene graph itself (RequiredPlugin).
void registerCoreComponents(Registry& registry);
}
