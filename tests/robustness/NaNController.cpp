// A deliberately broken controller plugin for the robustness tests (tests/robustness): a force law
// that commands `force` (mN) on every cable until the control sample `nanAtSample`, where it
// returns NaN, as a user law dividing by a zero norm would. Loaded by the test scenes through
// RequiredPlugin; ControllerTask must stop the run at that sample with a message naming it.
#include "control/Controller.h"
#include "core/Plugin.h"
#include "core/Registry.h"

#include <limits>

namespace robustness {

class NaNController : public soro::Controller {
public:
    soro::Attr<int> nanAtSample{this, "nanAtSample", 3, "", "The control sample at which the law returns NaN", soro::Check().atLeast(0)};
    soro::Attr<double> force{this, "force", 1.0, "mN", "The force commanded on every cable before that sample"};

    std::unique_ptr<soro::ControlLaw> makeLaw() const override;
};

class NaNLaw final : public soro::ControlLaw {
public:
    explicit NaNLaw(const NaNController& controller) : controller_(controller) {}
    void calcCommands(const soro::ControlContext& context, std::vector<soro::ActuatorCommand>& commands) override {
        const bool broken = context.sample >= controller_.nanAtSample.get();
        const double value = broken ? std::numeric_limits<double>::quiet_NaN() : controller_.force.get();
        for (auto& c : commands) c = {soro::ActuatorCommand::Kind::Force, value};
    }

private:
    const NaNController& controller_;
};

std::unique_ptr<soro::ControlLaw> NaNController::makeLaw() const { return std::make_unique<NaNLaw>(*this); }

void registerComponents(soro::Registry& registry) {
    registry.add<NaNController>("NaNController", "Test plugin: force commands until nanAtSample, then NaN (tests/robustness)");
}

}  // namespace robustness

SORO_PLUGIN(robustness::registerComponents)
