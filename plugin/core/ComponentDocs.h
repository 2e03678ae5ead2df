#pragma once
// The reference of every registered component, generated from the attribute declarations:
// `soro components` prints it and docs/components.md is this text in markdown.
#include "core/Registry.h"

namespace soro {

// format: "text" or "markdown"; `only` restricts to one component (throws std::invalid_argument
// with suggestions when unknown).
std::string formatComponentReference(const Registry& registry, const std::string& format, const std::string& only = "");

}  // namespace soro
