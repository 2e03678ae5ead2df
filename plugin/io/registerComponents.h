#pragma once
#include "core/Registry.h"

namespace soro {
// The io module: outputs written during runs.
void registerIoComponents(Registry& registry);
}
