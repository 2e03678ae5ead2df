#pragma once
// A Scene is a built model: the tree of nodes and components, the registry that made them, and
// the Simbody system they form, with its initial State. It is read-only once built; runs
// (solver/Simulation) copy the initial State and keep everything that changes. Many scenes may
// live in one process; one scene runs one simulation at a time.
#include "core/Plugin.h"
#include "core/Registry.h"
#include "core/SceneDescription.h"
#include "core/SystemBuilder.h"

#include <functional>
#include <memory>

namespace soro {

// `--set PATH=VALUE`: PATH is node names from the root down, then element.attribute, e.g.
// "Robot/hinge.axis" (a node's own attribute: "Robot.dt"; the root's: ".dt" or "root.dt").
struct AttributeOverride {
    std::string path;
    std::string value;
    // Where the override was written (a sweep file's <Set>); diagnostics about it point there.
    // Empty file: "--set PATH=VALUE" (the command line).
    SourceLocation location;
    SourceLocation pathLocation;  // where PATH was written, for errors about it (empty file: `location`)
};

struct SceneOptions {
    std::vector<std::string> pluginDirectories;  // searched for RequiredPlugin without a path
    std::vector<AttributeOverride> overrides;
};

class Scene {
public:
    // Throw SceneError with every diagnostic found.
    static std::unique_ptr<Scene> loadFile(const std::string& path, const SceneOptions& options = {});
    static std::unique_ptr<Scene> loadText(const std::string& xml, const std::string& virtualPath,
                                           const SceneOptions& options = {});
    static std::unique_ptr<Scene> build(ElementDesc description, const std::string& file, const SceneOptions& options = {});
    ~Scene();

    const std::string& getFile() const { return file_; }
    // The file's stem ("pendulum" for scenes/pendulum.xml).
    std::string getName() const;
    const Node& getRoot() const { return *root_; }
    const Registry& getRegistry() const { return registry_; }
    // Every component, in tree order (a node's components, then its child nodes).
    std::vector<Component*> getComponents() const;
    // Component by path from the root ("/Robot/hinge" or "Robot/hinge"); nullptr if none.
    Component* findComponent(const std::string& path) const;

    const SystemBuilder& getSystem() const { return *system_; }
    SystemBuilder& updSystem() { return *system_; }
    const SimTK::State& getInitialState() const { return initialState_; }
    double getSamplePeriod() const { return root_->getDt(); }

    // While building: initialise `component` now if it is not yet (a component whose init needs
    // another one's results, e.g. a BoxROI the positions of its node's MechanicalObject).
    void requireInitialized(Component& component);
    // Notes found while building (e.g. cells dropped from a mesh); `soro` prints them.
    void addNote(const SourceLocation& where, const std::string& message);
    const std::vector<Diagnostic>& getNotes() const { return notes_; }

private:
    Scene() = default;
    friend class SceneBuilder;
    std::string file_;
    std::vector<std::shared_ptr<PluginLibrary>> plugins_;  // first member: unloaded last
    Registry registry_;
    std::unique_ptr<Node> root_;
    std::unique_ptr<SystemBuilder> system_;
    SimTK::State initialState_;
    std::function<void(Component&)> initializer_;  // set while building
    std::vector<Diagnostic> notes_;
};

// Resolves a link text ("@name", "@../sub/name", "@/abs/name") seen from `from`; nullptr and a
// message in `error` when it names nothing.
Component* resolveComponentLink(const Node& from, const std::string& linkText, std::string& error);

}  // namespace soro
