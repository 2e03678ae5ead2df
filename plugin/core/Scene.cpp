#include "core/Scene.h"

#include "core/ElementReader.h"
#include "core/OutputWriter.h"

#include "core/RequiredPlugin.h"
#include "core/XmlReader.h"

#include <filesystem>
#include <map>
#include <set>

namespace soro {

namespace fs = std::filesystem;

namespace {

const std::set<char> kForbiddenNameChars = {'/', '.', '@', ' ', '\t', '\n', '=', '"', '\''};

bool isValidName(const std::string& name) {
    if (name.empty()) return false;
    for (char c : name)
        if (kForbiddenNameChars.count(c)) return false;
    return name != "..";
}

std::vector<std::string> split(const std::string& text, char separator) {
    std::vector<std::string> parts;
    size_t start = 0;
    while (true) {
        size_t end = text.find(separator, start);
        parts.push_back(text.substr(start, end - start));
        if (end == std::string::npos) break;
        start = end + 1;
    }
    return parts;
}

// Walks node names of a relative or absolute path; the last segment is not consumed.
const Node* walkNodes(const Node& from, const std::vector<std::string>& segments, std::string& error) {
    const Node* node = &from;
    for (size_t i = 0; i + 1 < segments.size(); ++i) {
        const std::string& s = segments[i];
        if (s.empty() || s == ".") continue;
        if (s == "..") {
            if (!node->getParent()) {
                error = "the path goes above the root node";
                return nullptr;
            }
            node = node->getParent();
            continue;
        }
        const Node* child = node->findChild(s);
        if (!child) {
            std::vector<std::string> names;
            for (const auto& n : node->getChildren()) names.push_back(n->getName());
            error = "no node named '" + s + "' in " + node->getPath() + didYouMean(s, names);
            return nullptr;
        }
        node = child;
    }
    return node;
}

}  // namespace

Component* resolveComponentLink(const Node& from, const std::string& linkText, std::string& error) {
    std::string path = linkText.substr(1);  // drop '@'
    if (path.empty()) {
        error = "empty link";
        return nullptr;
    }
    std::vector<std::string> segments = split(path, '/');
    const std::string& target = segments.back();
    if (segments.size() == 1) {
        // '@name': this node, then its ancestors.
        for (const Node* node = &from; node; node = node->getParent())
            if (Component* c = node->findComponent(target)) return c;
        std::vector<std::string> names;
        for (const Node* node = &from; node; node = node->getParent())
            for (const auto& c : node->getComponents()) names.push_back(c->getName());
        error = "no component named '" + target + "' in " + from.getPath() + " or its ancestors" + didYouMean(target, names);
        return nullptr;
    }
    const Node* start = &from;
    if (path[0] == '/') {
        while (start->getParent()) start = start->getParent();
    }
    const Node* node = walkNodes(*start, segments, error);
    if (!node) return nullptr;
    if (Component* c = node->findComponent(target)) return c;
    std::vector<std::string> names;
    for (const auto& c : node->getComponents()) names.push_back(c->getName());
    error = "no component named '" + target + "' in " + node->getPath() + didYouMean(target, names);
    return nullptr;
}

// Turns a scene description into a built Scene, phase by phase (see core/Component.h).
class SceneBuilder {
public:
    SceneBuilder(Scene& scene, const SceneOptions& options) : scene_(scene), options_(options) {}

    void run(ElementDesc& description) {
        if (description.tag != "Node")
            throw SceneError(description.location, "the root element must be <Node>, got <" + description.tag + ">");
        applyOverrides(description);
        registerBuiltinComponents(scene_.registry_);
        scene_.registry_.setModule("scene");
        loadPlugins(description);

        scene_.root_ = makeNode(description, nullptr);
        diagnostics_.throwIfErrors();
        bindLinks(*scene_.root_);
        diagnostics_.throwIfErrors();
        scene_.initializer_ = [this](Component& c) { initComponent(c); };
        for (Component* c : scene_.getComponents()) initComponent(*c);
        scene_.initializer_ = nullptr;
        checkOutputNames();
        buildSystem();
    }

private:
    struct DataLink {
        AttributeBase* attribute;
        Component* source;
        AttributeBase* sourceAttribute;
    };

    // ---- outputs: no two components write one file (core/OutputWriter.h) ----
    void checkOutputNames() {
        std::map<std::string, const Component*> writers;  // file (lexically normal) -> its first writer
        for (Component* c : scene_.getComponents()) {
            const auto* writer = dynamic_cast<const OutputWriter*>(c);
            if (!writer) continue;
            for (const OutputWriter::OutputName& output : writer->getOutputNames()) {
                const auto [it, first] = writers.emplace(std::filesystem::path(output.file).lexically_normal().string(), c);
                if (first) continue;
                c->fail(*output.attribute, "writes '" + output.file + "', as " + it->second->describe() + " (" + it->second->getLocation().str() +
                                               ") does: two outputs in one file would corrupt each other; give one of them another " +
                                               output.attribute->getName());
            }
        }
    }

    // ---- overrides: the scene's <Set>, then --set PATH=VALUE, on the description ----
    // <Set path="Node/component.attribute" value="..."/>, a child of the root: the scene changes an
    // attribute of a part it includes (scenes/paper/aopc.xml: the servos' calibration of
    // include/plant.xml), in document order, before the command line's --set (which wins).
    static std::vector<AttributeOverride> takeSceneSets(ElementDesc& root) {
        std::vector<AttributeOverride> sets;
        std::vector<ElementDesc> kept;
        for (ElementDesc& child : root.children) {
            if (child.tag != "Set") {
                rejectNestedSets(child);
                kept.push_back(std::move(child));
                continue;
            }
            const ElementReader set(child, {"path", "value"});
            if (!child.children.empty()) throw SceneError(child.children.front().location, "<Set>: takes no child elements");
            const AttributeDesc &path = set.given("path"), &value = set.given("value");  // the value may be empty (an empty list)
            sets.push_back({path.value, value.value, value.location, path.location});
        }
        root.children = std::move(kept);
        return sets;
    }
    static void rejectNestedSets(const ElementDesc& element) {
        for (const ElementDesc& child : element.children) {
            if (child.tag == "Set") throw SceneError(child.location, "<Set>: only as a child of the root <Node> (its path starts there)");
            rejectNestedSets(child);
        }
    }
    void applyOverrides(ElementDesc& root) {
        std::vector<AttributeOverride> overrides = takeSceneSets(root);
        overrides.insert(overrides.end(), options_.overrides.begin(), options_.overrides.end());
        for (const auto& o : overrides) {
            const SourceLocation valueWhere = o.location.file.empty() ? SourceLocation{"--set " + o.path + "=" + o.value, 0, 0} : o.location;
            const SourceLocation where = o.pathLocation.file.empty() ? valueWhere : o.pathLocation;
            size_t dot = o.path.rfind('.');
            if (dot == std::string::npos || dot + 1 == o.path.size())
                throw SceneError(where, "expected PATH=VALUE with PATH like Node/component.attribute");
            std::string attribute = o.path.substr(dot + 1);
            std::string elementPath = o.path.substr(0, dot);
            if (!elementPath.empty() && elementPath[0] == '/') elementPath.erase(0, 1);
            ElementDesc* element = &root;
            if (!elementPath.empty() && elementPath != root.name() && !(root.name().empty() && elementPath == "root")) {
                for (const std::string& segment : split(elementPath, '/')) {
                    ElementDesc* next = nullptr;
                    std::vector<std::string> names;
                    for (auto& child : element->children) {
                        std::string childName = child.name().empty() ? child.tag : child.name();
                        names.push_back(childName);
                        if (childName == segment) next = &child;
                    }
                    if (!next)
                        throw SceneError(where, "no element named '" + segment + "' in '" +
                                                    (element == &root ? std::string("root") : element->name()) + "'" +
                                                    didYouMean(segment, names));
                    element = next;
                }
            }
            element->setAttribute(attribute, o.value, valueWhere);
        }
    }

    // ---- plugins: every RequiredPlugin, before any other component is made ----
    void loadPlugins(const ElementDesc& element) {
        for (const auto& child : element.children) {
            if (child.tag == "RequiredPlugin") loadPlugin(child);
            if (child.tag == "Node") loadPlugins(child);
        }
    }

    void loadPlugin(const ElementDesc& element) {
        std::string name = element.name();
        if (name.empty()) throw SceneError(element.location, "RequiredPlugin: missing required attribute 'name'");
        std::string path;
        SourceLocation where = element.location;
        if (const AttributeDesc* given = element.findAttribute("path")) {
            path = given->location.resolvePath(given->value);
            where = given->location;
        } else {
            std::vector<std::string> tried;
            for (const auto& dir : options_.pluginDirectories) {
                for (const std::string& file : {"lib" + name + ".so", name + ".so"}) {
                    fs::path candidate = fs::path(dir) / file;
                    tried.push_back(candidate.string());
                    std::error_code ec;  // a name too long for the system is not there
                    if (path.empty() && fs::exists(candidate, ec)) path = candidate.string();
                }
            }
            if (path.empty()) {
                std::string list;
                for (const auto& t : tried) list += (list.empty() ? "" : ", ") + t;
                throw SceneError(element.location, "RequiredPlugin '" + name + "': no plugin library found " +
                                                        (tried.empty() ? std::string("(give 'path' or pass --plugin-path DIR)")
                                                                       : "(tried " + list + ")"));
            }
        }
        scene_.plugins_.push_back(soro::loadPlugin(path, name, scene_.registry_, where));
        scene_.registry_.setModule("scene");
    }

    // ---- instantiation and literal attributes ----
    std::unique_ptr<Node> makeNode(const ElementDesc& element, Node* parent) {
        auto node = std::make_unique<Node>();
        node->parent_ = parent;
        node->setLocation(element.location);
        setAttributes(*node, element, "Node");
        if (!node->name.isSet()) node->name.set(parent ? "node" : "root");
        checkName(*node, "Node", element);

        std::map<std::string, SourceLocation> explicitNames;
        std::map<std::string, int> implicitCount;
        auto claimName = [&](Base& child, const ElementDesc& childElement, const std::string& what) {
            if (child.name.isSet()) {
                auto [it, fresh] = explicitNames.emplace(child.getName(), childElement.location);
                if (!fresh)
                    diagnostics_.error(childElement.location, what + " '" + child.getName() + "': duplicate name among the children of " +
                                                                  node->getPath() + " (first used at " + it->second.str() + ")");
            } else {
                // Unnamed: the class name, numbered from the second one on (as SOFA does).
                int n = ++implicitCount[child.getName()];
                if (n > 1) child.name.set(child.getName() + std::to_string(n));
            }
        };

        for (const ElementDesc& childElement : element.children) {
            if (childElement.tag == "Node") {
                auto child = makeNode(childElement, node.get());
                claimName(*child, childElement, "Node");
                node->children_.push_back(std::move(child));
                continue;
            }
            const ComponentInfo* info = scene_.registry_.find(childElement.tag);
            if (!info) {
                std::vector<std::string> names = scene_.registry_.getNames();
                names.push_back("Node");
                names.push_back("Include");
                names.push_back("Set");
                diagnostics_.error(childElement.location, "unknown component '" + childElement.tag + "'" +
                                                              didYouMean(childElement.tag, names));
                continue;
            }
            std::unique_ptr<Component> component = info->create();
            component->className_ = info->name;
            component->node_ = node.get();
            component->setLocation(childElement.location);
            component->name.set(info->name);
            setAttributes(*component, childElement, info->name);
            checkName(*component, info->name, childElement);
            claimName(*component, childElement, info->name);
            for (const auto& c : childElement.children)
                diagnostics_.error(c.location, info->name + " '" + component->getName() + "': a component cannot contain <" + c.tag +
                                                   "> (put it in a <Node>)");
            node->components_.push_back(std::move(component));
        }
        return node;
    }

    void checkName(Base& object, const std::string& className, const ElementDesc& element) {
        if (isValidName(object.getName())) return;
        const AttributeDesc* given = element.findAttribute("name");
        diagnostics_.error(given ? given->location : element.location,
                           className + " '" + object.getName() + "': attribute 'name': names cannot be empty or contain / . @ = quotes or spaces");
    }

    void setAttributes(Base& object, const ElementDesc& element, const std::string& className) {
        auto describe = [&] {
            const AttributeDesc* n = element.findAttribute("name");
            return className + " '" + (n ? n->value : className) + "'";
        };
        for (const AttributeDesc& given : element.attributes) {
            AttributeBase* attribute = object.findAttribute(given.name);
            if (!attribute) {
                diagnostics_.error(given.location, describe() + ": unknown attribute '" + given.name + "'" +
                                                       didYouMean(given.name, object.getAttributeNames()));
                continue;
            }
            if (attribute->getCheck().isOutput) {
                diagnostics_.error(given.location, describe() + ": attribute '" + given.name +
                                                       "' is an output (computed by the component); it cannot be set");
                continue;
            }
            attribute->markSet(given.location);
            bool isLink = !given.value.empty() && given.value[0] == '@';
            if (isLink && attribute->getName() != "name") {
                attribute->setLinkText(given.value);
                continue;
            }
            try {
                attribute->parse(given.value);
            } catch (const ValueError& e) {
                diagnostics_.error(given.location, describe() + ": attribute '" + given.name + "': " + e.message);
            }
        }
        for (AttributeBase* attribute : object.getAttributes())
            if (attribute->getCheck().isRequired && !attribute->isSet())
                diagnostics_.error(element.location, describe() + ": missing required attribute '" + attribute->getName() +
                                                         "' (" + attribute->getHelp() + ")");
    }

    // ---- links ----
    void bindLinks(Node& node) {
        for (const auto& component : node.components_) {
            for (AttributeBase* attribute : component->getAttributes()) {
                const std::string& text = attribute->getLinkText();
                if (text.empty()) continue;
                auto report = [&](const std::string& message) {
                    diagnostics_.error(attribute->getLocation(),
                                       component->describe() + ": attribute '" + attribute->getName() + "': " + message);
                };
                if (attribute->getKind() == AttrKind::Link) {
                    bindObjectLink(node, *component, static_cast<LinkBase&>(*attribute), report);
                } else {
                    bindDataLink(node, *component, *attribute, report);
                }
            }
        }
        for (const auto& child : node.children_) bindLinks(*child);
    }

    template <class Report>
    void bindObjectLink(const Node& node, Component& owner, LinkBase& link, Report report) {
        std::string error;
        Component* target = resolveComponentLink(node, link.getLinkText(), error);
        if (!target) return report("broken link '" + link.getLinkText() + "': " + error);
        if (target == &owner) return report("link '" + link.getLinkText() + "' refers to the component itself");
        if (!link.bind(target))
            return report("link '" + link.getLinkText() + "' refers to " + target->describe() + ", expected a " + link.getTargetType());
        dependencies_[&owner].push_back(target);
    }

    template <class Report>
    void bindDataLink(const Node& node, Component& owner, AttributeBase& attribute, Report report) {
        const std::string& text = attribute.getLinkText();
        size_t slash = text.rfind('/');
        size_t dot = text.find('.', slash == std::string::npos ? 0 : slash);
        if (dot == std::string::npos)
            return report("'" + text + "' is not a data link: expected '@component.attribute' for a value of type " +
                          attribute.getTypeName());
        std::string error;
        Component* source = resolveComponentLink(node, text.substr(0, dot), error);
        if (!source) return report("broken link '" + text + "': " + error);
        std::string sourceName = text.substr(dot + 1);
        AttributeBase* sourceAttribute = source->findAttribute(sourceName);
        if (!sourceAttribute)
            return report("broken link '" + text + "': " + source->describe() + " has no attribute '" + sourceName + "'" +
                          didYouMean(sourceName, source->getAttributeNames()));
        if (sourceAttribute->getKind() != attribute.getKind())
            return report("link '" + text + "' is a " + sourceAttribute->getTypeName() + ", expected a " + attribute.getTypeName());
        if (source == &owner && sourceAttribute == &attribute) return report("link '" + text + "' refers to itself");
        dataLinks_[&owner].push_back({&attribute, source, sourceAttribute});
    }

    // ---- init in dependency order ----
    void initComponent(Component& component) {
        int& status = initStatus_[&component];
        if (status == 2) return;
        if (status == 1) {
            std::string chain;
            for (const Component* c : initStack_) chain += c->describe() + " -> ";
            component.fail("circular data links: " + chain + component.describe());
        }
        status = 1;
        initStack_.push_back(&component);
        for (const DataLink& link : dataLinks_[&component]) {
            initComponent(*link.source);
            try {
                link.attribute->copyFrom(*link.sourceAttribute);
            } catch (const ValueError& e) {
                component.fail(*link.attribute, "value from '" + link.attribute->getLinkText() + "': " + e.message);
            }
        }
        // Object-link targets are initialised first where possible (a mesh before its users);
        // object links may legitimately form cycles, so a target being initialised is skipped.
        for (Component* target : dependencies_[&component])
            if (initStatus_[target] == 0) initComponent(*target);
        initStack_.pop_back();
        guard(component, [&] { component.init(scene_); });
        initStatus_[&component] = 2;
    }

    template <class F>
    static void guard(Component& component, F&& f) {
        try {
            f();
        } catch (const SceneError&) {
            throw;
        } catch (const std::exception& e) {
            throw SceneError(component.getLocation(), component.describe() + ": " + e.what());
        }
    }

    // ---- the Simbody system and its initial state ----
    void buildSystem() {
        scene_.system_ = std::make_unique<SystemBuilder>(scene_.root_->getDt(), scene_.root_->getGravity());
        SystemBuilder& builder = *scene_.system_;
        std::vector<Component*> components = scene_.getComponents();
        for (Component* c : components) guard(*c, [&] { builder.build(*c); });
        SimTK::State state = builder.updSystem().realizeTopology();
        builder.getSystem().realizeModel(state);
        for (Component* c : components) guard(*c, [&] { c->initializeState(builder, state); });
        // Prescribed motions set their q and u at t = 0.
        builder.getSystem().realize(state, SimTK::Stage::Time);
        builder.getSystem().prescribe(state);
        builder.getSystem().realize(state, SimTK::Stage::Velocity);
        scene_.initialState_ = state;
    }

    Scene& scene_;
    const SceneOptions& options_;
    Diagnostics diagnostics_;
    std::map<Component*, std::vector<DataLink>> dataLinks_;
    std::map<Component*, std::vector<Component*>> dependencies_;
    std::map<const Component*, int> initStatus_;  // 0 new, 1 in progress, 2 done
    std::vector<const Component*> initStack_;
};

std::unique_ptr<Scene> Scene::loadFile(const std::string& path, const SceneOptions& options) {
    return build(readSceneFile(path), path, options);
}

std::unique_ptr<Scene> Scene::loadText(const std::string& xml, const std::string& virtualPath, const SceneOptions& options) {
    return build(readSceneText(xml, virtualPath), virtualPath, options);
}

std::unique_ptr<Scene> Scene::build(ElementDesc description, const std::string& file, const SceneOptions& options) {
    std::unique_ptr<Scene> scene(new Scene());
    scene->file_ = file;
    SceneBuilder(*scene, options).run(description);
    return scene;
}

Scene::~Scene() {
    // Components (whose code may live in a plugin) go before the plugin libraries close.
    system_.reset();
    root_.reset();
}

void Scene::requireInitialized(Component& component) {
    // Once the scene is built every component is initialised (a look-up made afterwards, e.g. the
    // viewer's recording finding the force fields of the soft bodies, has nothing to wait for).
    if (!initializer_ && system_) return;
    if (!initializer_) throw std::logic_error("Scene::requireInitialized called outside the building of the scene");
    initializer_(component);
}

void Scene::addNote(const SourceLocation& where, const std::string& message) {
    notes_.push_back({Diagnostic::Severity::Note, where, message});
}

std::string Scene::getName() const { return fs::path(file_).stem().string(); }

namespace {
void collect(const Node& node, std::vector<Component*>& out) {
    for (const auto& c : node.getComponents()) out.push_back(c.get());
    for (const auto& n : node.getChildren()) collect(*n, out);
}
}  // namespace

std::vector<Component*> Scene::getComponents() const {
    std::vector<Component*> all;
    if (root_) collect(*root_, all);
    return all;
}

Component* Scene::findComponent(const std::string& path) const {
    std::string error;
    std::string absolute = path.empty() || path[0] != '/' ? "/" + path : path;
    return resolveComponentLink(*root_, "@" + absolute, error);
}

}  // namespace soro
