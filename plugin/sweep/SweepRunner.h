#pragma once
// Running the variants of a sweep (docs/sweeps.md). A SweepPlan holds the sweep file, its
// variants and the base scene's description, read once; each variant's scene is built from that
// description with the variant's overrides (no re-reading of the XML and its includes), run, and
// dropped. runVariants() spreads variants over worker threads, each with its own scenes and runs;
// results go to a sink called by one thread at a time, in completion order.
#include "sweep/DesignMetrics.h"
#include "sweep/SweepFile.h"
#include "sweep/SweepResults.h"

#include <atomic>
#include <functional>
#include <memory>

namespace soro::sweep {

class SweepPlan {
public:
    // Reads the sweep file and the base scene's description; throws SceneError.
    SweepPlan(const std::string& sweepFile, SceneOptions sceneOptions = {});

    const SweepFile& getSweep() const { return sweep_; }
    const std::vector<Variant>& getVariants() const { return variants_; }
    std::vector<std::string> getParameterNames() const;

    // The scene of a variant (the base scene with its overrides); throws SceneError.
    std::unique_ptr<Scene> buildVariant(const Variant& variant) const;
    // The base scene as written (the nominal design).
    std::unique_ptr<Scene> buildNominal() const;
    // Builds the scenes of the given variants and checks them for the sweep's metrics, before any
    // runs: throws one SceneError with the diagnostics of every variant that fails (each message
    // names the variant and its parameter values), at most `maxReported` variants.
    void validate(const std::vector<int>& variants, size_t maxReported = 10) const;
    // "height=60, radius=10"
    std::string describe(const Variant& variant) const;

private:
    SweepFile sweep_;
    std::vector<Variant> variants_;
    ElementDesc base_;
    SceneOptions sceneOptions_;
};

// Builds and evaluates one variant; a failure (a scene error, a solver that does not converge)
// gives status "failed" with the message. Throws Interrupted when *stop becomes true.
VariantResult evaluateVariant(const SweepPlan& plan, const Variant& variant, const std::vector<Eigen::VectorXd>& targets,
                              const std::atomic<bool>* stop);

// Evaluates the variants `which` (indices into plan.getVariants()) on `jobs` threads; `sink`
// receives each result (one call at a time). Returns when all are done, or, after *stop, when
// the running ones stopped (those are not passed to the sink).
void runVariants(const SweepPlan& plan, const std::vector<int>& which, const std::vector<Eigen::VectorXd>& targets, int jobs,
                 const std::function<void(const VariantResult&)>& sink, const std::atomic<bool>* stop);

}  // namespace soro::sweep
