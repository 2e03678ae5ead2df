// Scene graph: links, data links in dependency order, context inheritance, overrides, the
// per-scene registry and the generated component reference.
#include "SceneTestUtil.h"

#include "core/ComponentDocs.h"
#include "multibody/Joint.h"
#include "multibody/SpringDamper.h"

using namespace soro;
using namespace soro::test;

TEST(Scene, LinkSearchesThisNodeThenAncestors) {
    auto scene = Scene::loadText(sceneXml(R"(
    <RigidBody name="base" mass="1"/>
    <WeldJoint name="weld" child="@base"/>
    <Node name="Arm">
        <RigidBody name="link" mass="1" position="0 0 -10"/>
        <PinJoint name="hinge" parent="@base" child="@link"/>
    </Node>)"),
                                 "links.xml");
    auto* hinge = dynamic_cast<PinJoint*>(scene->findComponent("Arm/hinge"));
    ASSERT_NE(hinge, nullptr);
    EXPECT_EQ(hinge->parent.get(), scene->findComponent("/base"));
    EXPECT_EQ(hinge->child.get(), scene->findComponent("/Arm/link"));
}

TEST(Scene, RelativeAndAbsoluteLinkPaths) {
    auto scene = Scene::loadText(sceneXml(R"(
    <Node name="Bodies">
        <RigidBody name="a" mass="1"/>
        <RigidBody name="b" mass="1" position="0 0 -10"/>
    </Node>
    <Node name="Joints">
        <FreeJoint name="ja" child="@../Bodies/a"/>
        <PinJoint name="jb" parent="@/Bodies/a" child="@/Bodies/b"/>
    </Node>)"),
                                 "paths.xml");
    auto* ja = dynamic_cast<FreeJoint*>(scene->findComponent("/Joints/ja"));
    auto* jb = dynamic_cast<PinJoint*>(scene->findComponent("/Joints/jb"));
    ASSERT_TRUE(ja && jb);
    EXPECT_EQ(ja->child.get(), scene->findComponent("/Bodies/a"));
    EXPECT_EQ(jb->parent.get(), scene->findComponent("/Bodies/a"));
    EXPECT_EQ(jb->child.get(), scene->findComponent("/Bodies/b"));
}

TEST(Scene, DataLinksAreResolvedInDependencyOrder) {
    // 'first' copies from 'second', which copies from 'third', declared last: the values must
    // still flow, because data links are resolved in dependency order, not document order.
    auto scene = Scene::loadText(sceneXml(R"(
    <RigidBody name="first" mass="@second.mass" position="@third.position"/>
    <RigidBody name="second" mass="@third.mass"/>
    <RigidBody name="third" mass="2.5" position="1 2 3"/>
    <FreeJoint name="j1" child="@first"/>
    <FreeJoint name="j2" child="@second"/>
    <FreeJoint name="j3" child="@third"/>)"),
                                 "data.xml");
    auto* first = dynamic_cast<RigidBody*>(scene->findComponent("first"));
    ASSERT_NE(first, nullptr);
    EXPECT_EQ(first->mass.get(), 2.5);
    EXPECT_EQ(first->position.get(), Vec3(1, 2, 3));
    EXPECT_EQ(first->getMassProperties().getMass(), 2.5);
}

TEST(Scene, ValueIsOneNumberSharedByDataLinks) {
    // Two bodies in different nodes take their mass from one Value in an ancestor node; the
    // check of the receiving attribute (mass > 0) applies to the linked value too.
    auto scene = Scene::loadText(sceneXml(R"(
    <Value name="bobMass" value="0.25"/>
    <RigidBody name="a" mass="@bobMass.value"/>
    <RigidBody name="b" mass="@bobMass.value" position="0 0 1"/>
    <FreeJoint name="ja" child="@a"/>
    <FreeJoint name="jb" child="@b"/>)"),
                                 "value.xml");
    EXPECT_EQ(dynamic_cast<RigidBody*>(scene->findComponent("a"))->mass.get(), 0.25);
    EXPECT_EQ(dynamic_cast<RigidBody*>(scene->findComponent("b"))->mass.get(), 0.25);
    expectSceneError(sceneXml(R"(    <Value name="bobMass" value="-1"/>
    <RigidBody name="a" mass="@bobMass.value"/>
    <FreeJoint name="ja" child="@a"/>)"),
                     3, 25, "attribute 'mass'");
    expectSceneError(sceneXml(R"(    <Value name="bobMass"/>
)"),
                     2, 5, "attribute 'value'");
}

TEST(Scene, CircularDataLinksAreAnError) {
    std::string xml = sceneXml(R"(    <RigidBody name="a" mass="@b.mass"/>
    <RigidBody name="b" mass="@a.mass"/>
)");
    expectSceneError(xml, 2, 5, "circular data links: RigidBody 'a' -> RigidBody 'b' -> RigidBody 'a'");
}

TEST(Scene, ContextIsInherited) {
    auto scene = Scene::loadText(R"(<Node name="root" gravity="0 0 -1000" dt="0.05">
    <Node name="A">
        <Node name="B" dt="0.002"/>
    </Node>
</Node>)",
                                 "context.xml");
    const Node& a = *scene->getRoot().findChild("A");
    const Node& b = *a.findChild("B");
    EXPECT_EQ(a.getDt(), 0.05);
    EXPECT_EQ(b.getDt(), 0.002);
    EXPECT_EQ(b.getGravity(), Vec3(0, 0, -1000));
    EXPECT_EQ(scene->getSamplePeriod(), 0.05);
}

TEST(Scene, OverridesChangeAttributesBeforeBuilding) {
    SceneOptions options;
    options.overrides.push_back({"Pendulum/hinge.axis", "1 0 0"});
    options.overrides.push_back({"Pendulum/bob.mass", "3"});
    options.overrides.push_back({"root.dt", "0.02"});
    auto scene = Scene::loadFile(scenePath("pendulum.xml"), options);
    auto* hinge = dynamic_cast<PinJoint*>(scene->findComponent("Pendulum/hinge"));
    ASSERT_NE(hinge, nullptr);
    EXPECT_EQ(hinge->axis.get(), Vec3(1, 0, 0));
    EXPECT_EQ(dynamic_cast<RigidBody*>(scene->findComponent("Pendulum/bob"))->mass.get(), 3.0);
    EXPECT_EQ(scene->getSamplePeriod(), 0.02);
}

TEST(Scene, SetChangesAnAttributeOfAnIncludedPart) {
    // <Set> at the root changes what an included file wrote, in document order; --set wins.
    auto dir = freshDirectory("scene-set");
    std::filesystem::create_directories(dir / "parts");
    writeFile(dir / "parts/arm.xml", R"(<Node name="Arm">
    <RigidBody name="bob" mass="1" position="0 0 -10"/>
    <PinJoint name="hinge" child="@bob"/>
</Node>)");
    writeFile(dir / "main.xml", sceneXml("    <Include file=\"parts/arm.xml\"/>\n"
                                         "    <Set path=\"Arm/bob.mass\" value=\"2\"/>\n"
                                         "    <Set path=\"Arm/bob.mass\" value=\"3\"/>\n"
                                         "    <Set path=\"Arm/hinge.axis\" value=\"1 0 0\"/>\n"));
    auto scene = Scene::loadFile((dir / "main.xml").string());
    EXPECT_EQ(dynamic_cast<RigidBody*>(scene->findComponent("Arm/bob"))->mass.get(), 3.0);
    EXPECT_EQ(dynamic_cast<PinJoint*>(scene->findComponent("Arm/hinge"))->axis.get(), Vec3(1, 0, 0));
    EXPECT_EQ(scene->findComponent("Set"), nullptr);  // not a component
    SceneOptions options;
    options.overrides.push_back({"Arm/bob.mass", "5"});
    EXPECT_EQ(dynamic_cast<RigidBody*>(Scene::loadFile((dir / "main.xml").string(), options)->findComponent("Arm/bob"))->mass.get(), 5.0);
    // Errors point at the <Set>: a wrong path, a bad value, a misplaced or incomplete element.
    const auto errorOf = [&](const std::string& body) {
        writeFile(dir / "bad.xml", sceneXml("    <Include file=\"parts/arm.xml\"/>\n" + body));
        try {
            Scene::loadFile((dir / "bad.xml").string());
        } catch (const SceneError& e) {
            return e.diagnostics()[0].str();
        }
        return std::string("no error");
    };
    const std::string bad = (dir / "bad.xml").string();
    EXPECT_EQ(errorOf("    <Set path=\"Arm/bobb.mass\" value=\"2\"/>\n"),
              bad + ":3:10: error: no element named 'bobb' in 'Arm' (did you mean 'bob'?)");
    EXPECT_EQ(errorOf("    <Set path=\"Arm/bob.mass\" value=\"heavy\"/>\n"),
              bad + ":3:30: error: RigidBody 'bob': attribute 'mass': expected a number, got 'heavy'");
    EXPECT_EQ(errorOf("    <Set path=\"Arm/bob.mass\"/>\n"), bad + ":3:5: error: <Set>: missing required attribute 'value'");
    EXPECT_EQ(errorOf("    <Set path=\"Arm/bob.mass\" value=\"2\" vlaue=\"3\"/>\n"),
              bad + ":3:40: error: <Set>: unknown attribute 'vlaue' (did you mean 'value'?) (attributes: path, value)");
    EXPECT_EQ(errorOf("    <Node name=\"N\">\n        <Set path=\"Arm/bob.mass\" value=\"2\"/>\n    </Node>\n"),
              bad + ":4:9: error: <Set>: only as a child of the root <Node> (its path starts there)");
}

TEST(Scene, UnnamedComponentsAreNumbered) {
    auto scene = Scene::loadText(sceneXml("    <WriteState filename=\"a.csv\"/>\n    <WriteState filename=\"b.csv\"/>\n"), "n.xml");
    EXPECT_NE(scene->findComponent("WriteState"), nullptr);
    EXPECT_NE(scene->findComponent("WriteState2"), nullptr);
}

TEST(Scene, IncludeInsertsAnotherFile) {
    auto dir = freshDirectory("scene-include");
    writeFile(dir / "main.xml", sceneXml("    <Include file=\"parts/arm.xml\"/>\n"));
    std::filesystem::create_directories(dir / "parts");
    writeFile(dir / "parts/arm.xml", R"(<Group>
    <RigidBody name="bob" mass="1" position="0 0 -10"/>
    <PinJoint name="hinge" child="@bob"/>
</Group>)");
    auto scene = Scene::loadFile((dir / "main.xml").string());
    Component* bob = scene->findComponent("bob");
    ASSERT_NE(bob, nullptr);
    EXPECT_EQ(bob->getLocation().file, (dir / "main.xml").parent_path().string() + "/parts/arm.xml");
    EXPECT_EQ(bob->getLocation().line, 2);
}

TEST(Scene, EachSceneOwnsItsRegistry) {
    auto a = Scene::loadFile(scenePath("pendulum.xml"));
    auto b = Scene::loadFile(scenePath("double_pendulum.xml"));
    EXPECT_NE(&a->getRegistry(), &b->getRegistry());
    EXPECT_NE(a->getRegistry().find("PinJoint"), nullptr);
    EXPECT_EQ(a->getRegistry().find("ExampleLinearDamping"), nullptr);  // only scenes loading the plugin have it
}

TEST(Scene, ComponentReferenceListsEveryAttributeWithHelp) {
    Registry registry;
    registerBuiltinComponents(registry);
    for (const ComponentInfo* info : registry.getComponents()) {
        auto prototype = info->create();
        for (const AttributeBase* a : prototype->getAttributes()) EXPECT_FALSE(a->getHelp().empty()) << info->name << "." << a->getName();
    }
    std::string text = formatComponentReference(registry, "text", "PinJoint");
    EXPECT_NE(text.find("axis : vec3 = 0 0 1"), std::string::npos) << text;
    EXPECT_THROW(formatComponentReference(registry, "text", "PinJiont"), std::invalid_argument);
}

TEST(Scene, GeneratedComponentDocsAreUpToDate) {
    Registry registry;
    registerBuiltinComponents(registry);
    std::string expected = formatComponentReference(registry, "markdown");
    std::string committed = readFile(std::string(SORO_SOURCE_DIR) + "/docs/components.md");
    EXPECT_TRUE(committed == expected)
        << "docs/components.md is stale: regenerate it with build/bin/soro components --format markdown > docs/components.md";
}
