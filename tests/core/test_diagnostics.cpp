// The catalogue of bad scenes: each must stop the load with a message naming the file, the line
// and the column of the offending element or attribute. Expected columns are found in the test's
// own text (1 + position of the token), independently of the reader.
#include "SceneTestUtil.h"

using namespace soro;
using namespace soro::test;

namespace {

const std::string kBody = "    <RigidBody name=\"bob\" mass=\"1\" position=\"0 0 -100\"/>\n";

}  // namespace

TEST(Diagnostics, UnknownAttributeSuggestsClosest) {
    std::string joint = R"(    <PinJoint name="hinge" child="@bob" axsi="0 1 0"/>)";
    expectSceneError(sceneXml(kBody + joint + "\n"), 3, col(joint, "axsi"),
                     "PinJoint 'hinge': unknown attribute 'axsi' (did you mean 'axis'?)");
}

TEST(Diagnostics, UnknownComponentSuggestsClosest) {
    std::string joint = R"(    <PinJiont name="hinge" child="@bob"/>)";
    expectSceneError(sceneXml(kBody + joint + "\n"), 3, col(joint, "<PinJiont"),
                     "unknown component 'PinJiont' (did you mean 'PinJoint'?)");
}

TEST(Diagnostics, WrongNumberOfValues) {
    std::string joint = R"(    <PinJoint name="hinge" child="@bob" axis="0 1"/>)";
    expectSceneError(sceneXml(kBody + joint + "\n"), 3, col(joint, "axis"),
                     "PinJoint 'hinge': attribute 'axis': expected 3 numbers, got 2");
}

TEST(Diagnostics, WrongValueType) {
    std::string body = R"(    <RigidBody name="bob" mass="heavy"/>)";
    expectSceneError(sceneXml(body + "\n"), 2, col(body, "mass"),
                     "RigidBody 'bob': attribute 'mass': expected a number, got 'heavy'");
}

TEST(Diagnostics, NegativeMass) {
    std::string body = R"(    <RigidBody name="bob" mass="-2"/>)";
    expectSceneError(sceneXml(body + "\n"), 2, col(body, "mass"), "attribute 'mass': expected a value >= 0, got -2");
}

TEST(Diagnostics, NonFiniteNumber) {
    std::string body = R"(    <RigidBody name="bob" mass="1" position="0 nan 0"/>)";
    expectSceneError(sceneXml(body + "\n"), 2, col(body, "position"), "expected a finite number, got 'nan'");
}

TEST(Diagnostics, MissingRequiredAttribute) {
    std::string joint = R"(    <PinJoint name="hinge"/>)";
    expectSceneError(sceneXml(kBody + joint + "\n"), 3, col(joint, "<PinJoint"),
                     "PinJoint 'hinge': missing required attribute 'child'");
}

TEST(Diagnostics, DuplicateSiblingNames) {
    std::string second = R"(    <RigidBody name="bob" mass="2"/>)";
    expectSceneError(sceneXml(kBody + second + "\n"), 3, col(second, "<RigidBody"),
                     "RigidBody 'bob': duplicate name among the children of / (first used at bad.xml:2:5)");
}

TEST(Diagnostics, BrokenLinkSuggestsClosest) {
    std::string joint = R"(    <PinJoint name="hinge" child="@bobb"/>)";
    expectSceneError(sceneXml(kBody + joint + "\n"), 3, col(joint, "child"),
                     "PinJoint 'hinge': attribute 'child': broken link '@bobb': no component named 'bobb' in / or its "
                     "ancestors (did you mean 'bob'?)");
}

TEST(Diagnostics, LinkTypeMismatch) {
    std::string first = R"(    <PinJoint name="hinge" child="@bob"/>)";
    std::string second = R"(    <PinJoint name="hinge2" child="@hinge"/>)";
    expectSceneError(sceneXml(kBody + first + "\n" + second + "\n"), 4, col(second, "child"),
                     "attribute 'child': link '@hinge' refers to PinJoint 'hinge', expected a RigidBody");
}

TEST(Diagnostics, BrokenRelativePath) {
    std::string joint = R"(        <PinJoint name="hinge" child="@../Armm/bob"/>)";
    std::string xml = sceneXml("    <Node name=\"Arm\">\n" + kBody + "    </Node>\n    <Node name=\"Other\">\n" + joint +
                               "\n    </Node>\n");
    expectSceneError(xml, 6, col(joint, "child"), "broken link '@../Armm/bob': no node named 'Armm' in / (did you mean 'Arm'?)");
}

TEST(Diagnostics, BadBoolean) {
    std::string writer = R"(    <WriteState energy="yes"/>)";
    expectSceneError(sceneXml(writer + "\n"), 2, col(writer, "energy"),
                     "WriteState 'WriteState': attribute 'energy': expected true, false, 1 or 0, got 'yes'");
}

TEST(Diagnostics, BadChoiceSuggestsClosest) {
    std::string integrator = R"(    <MultibodyIntegrator method="RungeKuttaMersen"/>)";
    expectSceneError(sceneXml(integrator + "\n"), 2, col(integrator, "method"), "(did you mean 'RungeKuttaMerson'?)");
}

TEST(Diagnostics, OutOfRangeInteger) {
    std::string writer = R"(    <WriteState every="0"/>)";
    expectSceneError(sceneXml(writer + "\n"), 2, col(writer, "every"), "attribute 'every': expected a value >= 1, got 0");
}

TEST(Diagnostics, BodyWithoutJoint) {
    expectSceneError(sceneXml(kBody), 2, 5, "RigidBody 'bob': has no joint");
}

TEST(Diagnostics, BodyWithTwoJoints) {
    std::string second = R"(    <SliderJoint name="slide" child="@bob"/>)";
    expectSceneError(sceneXml(kBody + "    <PinJoint name=\"hinge\" child=\"@bob\"/>\n" + second + "\n"), 4,
                     col(second, "child"), "RigidBody 'bob' already has a joint (PinJoint 'hinge')");
}

TEST(Diagnostics, JointLoopIsACycle) {
    std::string a = R"(    <RigidBody name="a" mass="1"/>)";
    std::string b = R"(    <RigidBody name="b" mass="1"/>)";
    std::string ja = R"(    <PinJoint name="ja" parent="@b" child="@a"/>)";
    std::string jb = R"(    <PinJoint name="jb" parent="@a" child="@b"/>)";
    expectSceneError(sceneXml(a + "\n" + b + "\n" + ja + "\n" + jb + "\n"), 2, 5,
                     "circular dependency while building the system: RigidBody 'a' -> PinJoint 'ja' -> RigidBody 'b' -> "
                     "PinJoint 'jb' -> RigidBody 'a'");
}

TEST(Diagnostics, ZeroAxis) {
    std::string joint = R"(    <PinJoint name="hinge" child="@bob" axis="0 0 0"/>)";
    expectSceneError(sceneXml(kBody + joint + "\n"), 3, col(joint, "axis"), "attribute 'axis': the axis must not be zero");
}

TEST(Diagnostics, InvalidName) {
    std::string body = R"(    <RigidBody name="a/b" mass="1"/>)";
    expectSceneError(sceneXml(body + "\n"), 2, col(body, "name"), "names cannot be empty or contain");
}

TEST(Diagnostics, MalformedXml) {
    // The root <Node> is left open (the only </Node> closes "Arm"): reported where the parser
    // gives up, at the end of the last line.
    std::string xml = sceneXml("    <Node name=\"Arm\">\n");
    expectSceneError(xml, 3, 8, "malformed XML");
}

TEST(Diagnostics, MismatchedClosingTag) {
    std::string xml = "<Node name=\"root\">\n    <Node name=\"Arm\">\n    </Nod>\n</Node>\n";
    try {
        Scene::loadText(xml, "bad.xml");
        FAIL();
    } catch (const SceneError& e) {
        EXPECT_EQ(e.diagnostics()[0].location.line, 3);
        EXPECT_NE(e.diagnostics()[0].message.find("malformed XML: Start-end tags mismatch"), std::string::npos) << e.what();
    }
}

TEST(Diagnostics, TextInsideElement) {
    std::string xml = sceneXml("    stray words\n");
    expectSceneError(xml, 2, 5, "unexpected text inside the element");
}

TEST(Diagnostics, RootMustBeNode) {
    expectSceneError("<Scene/>\n", 1, 1, "the root element must be <Node>, got <Scene>");
}

TEST(Diagnostics, ComponentCannotContainElements) {
    std::string inner = R"(        <RigidBody name="inner" mass="1"/>)";
    std::string xml = sceneXml("    <WriteState>\n" + inner + "\n    </WriteState>\n");
    expectSceneError(xml, 3, col(inner, "<RigidBody"), "WriteState 'WriteState': a component cannot contain <RigidBody>");
}

TEST(Diagnostics, DataLinkToUnknownAttribute) {
    std::string second = R"(    <RigidBody name="twin" mass="@bob.mas"/>)";
    expectSceneError(sceneXml(kBody + second + "\n"), 3, col(second, "mass"),
                     "broken link '@bob.mas': RigidBody 'bob' has no attribute 'mas' (did you mean 'mass'?)");
}

TEST(Diagnostics, DataLinkTypeMismatch) {
    std::string second = R"(    <RigidBody name="twin" mass="@bob.position"/>)";
    expectSceneError(sceneXml(kBody + second + "\n"), 3, col(second, "mass"),
                     "link '@bob.position' is a vec3, expected a real");
}

TEST(Diagnostics, LinkedValueIsCheckedToo) {
    // A negative value reaching 'mass' through a data link is refused like a literal one.
    std::string source = R"(    <RigidBody name="src" mass="1" position="-1 0 0"/>)";
    std::string inner = R"(    <SpringDamper name="spring" body1="@src" stiffness="@src.mass" restLength="@src.massCenter"/>)";
    expectSceneError(sceneXml(source + "\n" + inner + "\n"), 3, col(inner, "restLength"),
                     "link '@src.massCenter' is a vec3, expected a real");
}

TEST(Diagnostics, MissingSceneFile) {
    try {
        Scene::loadFile("/nonexistent/dir/scene.xml");
        FAIL();
    } catch (const SceneError& e) {
        EXPECT_EQ(e.diagnostics()[0].location.file, "/nonexistent/dir/scene.xml");
        EXPECT_NE(std::string(e.what()).find("file not found: '/nonexistent/dir/scene.xml'"), std::string::npos) << e.what();
    }
}

TEST(Diagnostics, MissingIncludeNamesTheIncludingLine) {
    auto dir = freshDirectory("diag-missing-include");
    std::string include = R"(    <Include file="nothere.xml"/>)";
    writeFile(dir / "main.xml", sceneXml(include + "\n"));
    try {
        Scene::loadFile((dir / "main.xml").string());
        FAIL();
    } catch (const SceneError& e) {
        const Diagnostic& d = e.diagnostics()[0];
        EXPECT_EQ(d.location.file, (dir / "main.xml").string());
        EXPECT_EQ(d.location.line, 2);
        EXPECT_EQ(d.location.column, col(include, "file"));
        EXPECT_NE(d.message.find("file not found"), std::string::npos) << e.what();
    }
}

TEST(Diagnostics, ErrorInsideIncludedFileNamesThatFile) {
    auto dir = freshDirectory("diag-included-error");
    writeFile(dir / "main.xml", sceneXml("    <Include file=\"arm.xml\"/>\n"));
    std::string bad = R"(    <RigidBody name="bob" mass="1" posiiton="0 0 0"/>)";
    writeFile(dir / "arm.xml", "<Node name=\"Arm\">\n" + bad + "\n</Node>\n");
    try {
        Scene::loadFile((dir / "main.xml").string());
        FAIL();
    } catch (const SceneError& e) {
        const Diagnostic& d = e.diagnostics()[0];
        EXPECT_EQ(d.location.file, (dir / "arm.xml").string());
        EXPECT_EQ(d.location.line, 2);
        EXPECT_EQ(d.location.column, col(bad, "posiiton"));
        EXPECT_NE(d.message.find("unknown attribute 'posiiton' (did you mean 'position'?)"), std::string::npos) << e.what();
    }
}

TEST(Diagnostics, CyclicInclude) {
    auto dir = freshDirectory("diag-cyclic-include");
    writeFile(dir / "a.xml", sceneXml("    <Include file=\"b.xml\"/>\n"));
    std::string back = R"(    <Include file="a.xml"/>)";
    writeFile(dir / "b.xml", "<Group>\n" + back + "\n</Group>\n");
    try {
        Scene::loadFile((dir / "a.xml").string());
        FAIL();
    } catch (const SceneError& e) {
        const Diagnostic& d = e.diagnostics()[0];
        EXPECT_EQ(d.location.file, (dir / "b.xml").string());
        EXPECT_EQ(d.location.line, 2);
        EXPECT_EQ(d.location.column, col(back, "file"));
        EXPECT_NE(d.message.find("cyclic include: a.xml -> b.xml -> a.xml"), std::string::npos) << e.what();
    }
}

TEST(Diagnostics, PluginNotFound) {
    std::string plugin = R"(    <RequiredPlugin name="nonexistent_plugin"/>)";
    expectSceneError(sceneXml(plugin + "\n"), 2, 5, "RequiredPlugin 'nonexistent_plugin': no plugin library found");
}

TEST(Diagnostics, SeveralErrorsAreReportedTogether) {
    std::string xml = sceneXml("    <RigidBody name=\"a\" mas=\"1\"/>\n    <Foo/>\n    <RigidBody name=\"b\" mass=\"x\"/>\n");
    try {
        Scene::loadText(xml, "bad.xml");
        FAIL();
    } catch (const SceneError& e) {
        ASSERT_EQ(e.diagnostics().size(), 3u) << e.what();
        EXPECT_EQ(e.diagnostics()[0].location.line, 2);
        EXPECT_EQ(e.diagnostics()[1].location.line, 3);
        EXPECT_EQ(e.diagnostics()[2].location.line, 4);
        EXPECT_EQ(e.diagnostics()[0].str().rfind("bad.xml:2:", 0), 0u) << e.diagnostics()[0].str();
    }
}

TEST(Diagnostics, OverrideOfUnknownElement) {
    SceneOptions options;
    options.overrides.push_back({"Pendulum/hinj.axis", "0 1 0"});
    try {
        Scene::loadFile(scenePath("pendulum.xml"), options);
        FAIL();
    } catch (const SceneError& e) {
        EXPECT_EQ(e.diagnostics()[0].location.str(), "--set Pendulum/hinj.axis=0 1 0");
        EXPECT_NE(std::string(e.what()).find("no element named 'hinj' in 'Pendulum' (did you mean 'hinge'?)"), std::string::npos)
            << e.what();
    }
}

TEST(Diagnostics, OverrideOfUnknownAttribute) {
    SceneOptions options;
    options.overrides.push_back({"Pendulum/hinge.axsi", "0 1 0"});
    try {
        Scene::loadFile(scenePath("pendulum.xml"), options);
        FAIL();
    } catch (const SceneError& e) {
        EXPECT_EQ(e.diagnostics()[0].str(),
                  "--set Pendulum/hinge.axsi=0 1 0: error: PinJoint 'hinge': unknown attribute 'axsi' (did you mean 'axis'?)");
    }
}
