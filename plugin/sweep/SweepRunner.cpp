#include "sweep/SweepRunner.h"

#include "core/Diagnostics.h"
#include "core/XmlReader.h"

#include <algorithm>
#include <chrono>
#include <mutex>
#include <thread>

namespace soro::sweep {

SweepPlan::SweepPlan(const std::string& sweepFile, SceneOptions sceneOptions)
    : sweep_(readSweepFile(sweepFile)), variants_(makeVariants(sweep_)), base_(readSceneFile(sweep_.scene)), sceneOptions_(std::move(sceneOptions)) {}

std::vector<std::string> SweepPlan::getParameterNames() const {
    std::vector<std::string> names;
    for (const Parameter& p : sweep_.parameters) names.push_back(p.name);
    return names;
}

std::unique_ptr<Scene> SweepPlan::buildVariant(const Variant& variant) const {
    SceneOptions options = sceneOptions_;
    options.overrides.insert(options.overrides.end(), variant.overrides.begin(), variant.overrides.end());
    return Scene::build(base_, sweep_.scene, options);
}

std::unique_ptr<Scene> SweepPlan::buildNominal() const { return Scene::build(base_, sweep_.scene, sceneOptions_); }

std::string SweepPlan::describe(const Variant& variant) const {
    std::string s;
    for (size_t i = 0; i < sweep_.parameters.size(); ++i) s += (i ? ", " : "") + sweep_.parameters[i].name + "=" + variant.values[i];
    return s;
}

void SweepPlan::validate(const std::vector<int>& which, size_t maxReported) const {
    std::vector<Diagnostic> all;
    size_t failed = 0;
    // An error that variants repeat word for word (e.g. a Set path naming no element) is reported
    // once, with the other variants in a note: the first such error's text -> the variants repeating it.
    std::vector<std::pair<std::string, std::vector<int>>> seen;
    for (int index : which) {
        const Variant& v = variants_.at(static_cast<size_t>(index));
        try {
            checkSceneForSweep(*buildVariant(v), sweep_);
        } catch (const SceneError& e) {
            std::string text;
            for (const Diagnostic& d : e.diagnostics()) text += d.str() + "\n";
            auto same = std::find_if(seen.begin(), seen.end(), [&](const auto& s) { return s.first == text; });
            if (same != seen.end()) {
                same->second.push_back(v.index);
                continue;
            }
            seen.push_back({text, {}});
            if (++failed > maxReported) continue;
            for (Diagnostic d : e.diagnostics()) {
                d.message = "variant " + std::to_string(v.index) + " (" + describe(v) + "): " + d.message;
                all.push_back(std::move(d));
            }
            // Where the first failing variant's values come from, when the error is in the scene.
            if (failed == 1 && !e.diagnostics().empty() && e.diagnostics().front().location.file != sweep_.file)
                for (const AttributeOverride& o : v.overrides)
                    all.push_back({Diagnostic::Severity::Note, o.location,
                                   "variant " + std::to_string(v.index) + " sets " + o.path + "=\"" + o.value + "\" here"});
        }
    }
    for (const auto& [text, variants] : seen)
        if (!variants.empty()) {
            std::string list;
            for (size_t i = 0; i < variants.size() && i < 20; ++i) list += (i ? ", " : "") + std::to_string(variants[i]);
            if (variants.size() > 20) list += ", ...";
            all.push_back({Diagnostic::Severity::Note, sweep_.location,
                           "the same error in " + std::to_string(variants.size()) + " more variants (" + list + ")"});
            break;
        }
    if (failed > maxReported)
        all.push_back({Diagnostic::Severity::Note, sweep_.location, std::to_string(failed - maxReported) + " more variants fail in other ways"});
    if (!all.empty()) throw SceneError(std::move(all));
}

VariantResult evaluateVariant(const SweepPlan& plan, const Variant& variant, const std::vector<Eigen::VectorXd>& targets,
                              const std::atomic<bool>* stop) {
    const auto start = std::chrono::steady_clock::now();
    VariantResult result;
    result.variant = variant.index;
    result.parameters = variant.values;
    result.metrics.assign(getMetricNames(plan.getSweep()).size(), std::nan(""));
    try {
        std::unique_ptr<Scene> scene = plan.buildVariant(variant);
        Evaluation e = evaluateDesign(*scene, plan.getSweep(), targets, stop);
        result.metrics = std::move(e.metrics);
        result.message = e.note;
    } catch (const Interrupted&) {
        throw;
    } catch (const SceneError& e) {
        result.status = "failed";
        result.message = e.diagnostics().empty() ? e.what() : e.diagnostics().front().str();
    } catch (const std::exception& e) {
        result.status = "failed";
        result.message = e.what();
    }
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
}

void runVariants(const SweepPlan& plan, const std::vector<int>& which, const std::vector<Eigen::VectorXd>& targets, int jobs,
                 const std::function<void(const VariantResult&)>& sink, const std::atomic<bool>* stop) {
    std::atomic<size_t> next{0};
    std::mutex sinkMutex;
    std::exception_ptr failure;
    // Each worker takes the next pending variant until none is left (or stop).
    auto work = [&] {
        for (;;) {
            if (stop && stop->load()) return;
            const size_t i = next++;
            if (i >= which.size()) return;
            try {
                VariantResult r = evaluateVariant(plan, plan.getVariants().at(static_cast<size_t>(which[i])), targets, stop);
                std::lock_guard<std::mutex> lock(sinkMutex);
                if (!failure) sink(r);
            } catch (const Interrupted&) {
                return;
            } catch (...) {
                // The sink failed (e.g. the disk is full): stop everyone, rethrow below.
                std::lock_guard<std::mutex> lock(sinkMutex);
                if (!failure) failure = std::current_exception();
                next = which.size();
                return;
            }
        }
    };
    const int threads = std::max(1, std::min<int>(jobs, static_cast<int>(which.size())));
    if (threads == 1) {
        work();
    } else {
        std::vector<std::thread> pool;
        for (int t = 0; t < threads; ++t) pool.emplace_back(work);
        for (auto& t : pool) t.join();
    }
    if (failure) std::rethrow_exception(failure);
}

}  // namespace soro::sweep
