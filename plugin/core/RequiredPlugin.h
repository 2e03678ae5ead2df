#pragma once
#include "core/Component.h"

namespace soro {

// <RequiredPlugin name="my_plugin" path="lib/libmy_plugin.so"/>: loads a plugin library before
// the rest of the scene is built, so that its components can be used anywhere in the scene.
// Without `path`, the library lib<name>.so is looked for in the --plugin-path directories only.
class RequiredPlugin : public Component {
public:
    Attr<std::string> path{this, "path", "", "",
                           "Plugin library file, relative to the scene file (default: lib<name>.so in the --plugin-path directories)"};
};

}  // namespace soro
