<?xml version="1.0"?>
<!-- The pendulum of scenes/pendulum.xml, damped by a component from the example plugin.
     Run: build/bin/soro run examples/plugin/damped_pendulum.xml --plugin-path build/lib
     Units: mm, kg, s (forces in mN). -->
<Node name="root" gravity="0 0 -9810" dt="0.01">
    <RequiredPlugin name="soro_example_plugin"/>
    <MultibodyIntegrator accuracy="1e-8"/>
    <Node name="Pendulum">
        <RigidBody name="bob" mass="1" inertia="0 0 0" position="0 0 -500"/>
        <PinJoint name="hinge" child="@bob" location="0 0 500" axis="0 1 0" angle="5"/>
        <ExampleLinearDamping name="air" body="@bob" coefficient="0.2"/>
    </Node>
    <WriteState name="state" filename="damped_pendulum.csv" energy="true"/>
</Node>
