#pragma once
// Components that have values to write at each sample (a rigid body's pose and velocity, later a
// soft body's nodes) implement StateReporter; WriteState collects them from its node's subtree.
#include <string>
#include <vector>

namespace SimTK {
class State;
}

namespace soro {

class SystemBuilder;

class StateReporter {
public:
    virtual ~StateReporter() = default;
    // Column names without the prefix; WriteState adds "<component name>.".
    virtual std::vector<std::string> getColumnNames() const = 0;
    // Values for those columns, appended to `out`; the State is realized to Stage::Velocity.
    virtual void appendColumnValues(const SystemBuilder& system, const SimTK::State& state, std::vector<double>& out) const = 0;
};

}  // namespace soro
