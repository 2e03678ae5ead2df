#pragma once
// Copy on write for a value that soro updates at every sample and hands to readers without a copy
// (Simulation::shareState, ConstraintSolverTask::shareConstraintSpace: the Python module's numpy
// views). A reader holds a shared_ptr to it; soro never changes a value a reader holds: its
// writes go to a new value instead, so a reader's value neither changes nor dangles. While no
// reader holds it, the value is written in place (no allocation per sample).
#include <memory>

namespace soro {

// The value to write into: `value` itself, or, while a reader shares it, a copy of it that
// replaces it in `value` (the reader keeps the old one).
template <class T>
T& updUnshared(std::shared_ptr<T>& value) {
    if (value.use_count() > 1) value = std::make_shared<T>(*value);
    return *value;
}

// `value` becomes `next`: assigned in place, or, while a reader shares it, a new value (without
// copying the old one first).
template <class T>
void assignUnshared(std::shared_ptr<T>& value, const T& next) {
    if (value.use_count() > 1) value = std::make_shared<T>(next);
    else *value = next;
}

}  // namespace soro
