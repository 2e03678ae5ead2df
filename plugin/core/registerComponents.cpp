#include "core/registerComponents.h"

#include "core/RequiredPlugin.h"

namespace soro {

void registerCoreComponents(Registry& r) {
    r.setModule("core");
    r.add<RequiredPlugin>("RequiredPlugin", "Loads a plugin library that adds components (before the scene is built)");
}

}  // namespace soro
