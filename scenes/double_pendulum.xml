<?xml version="1.0"?>
<!-- A double pendulum of two rods (uniform cylinders 300 mm and 200 mm long, 10 mm radius, aluminium)
     hinged about the World y axis, released from 90 and -60 degrees: chaotic but energy-conserving.
     Units: mm, kg, s (forces in mN); gravity 0 0 -9810 mm/s^2. -->
<Node name="root" gravity="0 0 -9810" dt="0.01">
    <MultibodyIntegrator method="RungeKuttaMerson" accuracy="1e-8"/>
    <Node name="Arm">
        <!-- Each rod's frame is at its centre; the cylinder axis (z) hangs along -z. -->
        <RigidBody name="upper" shape="cylinder" radius="10" height="300" density="2.7e-6" position="0 0 -150"/>
        <PinJoint name="shoulder" child="@upper" location="0 0 150" axis="0 1 0" angle="90"/>
        <RigidBody name="lower" shape="cylinder" radius="10" height="200" density="2.7e-6" position="0 0 -400"/>
        <PinJoint name="elbow" parent="@upper" child="@lower" location="0 0 100" axis="0 1 0" angle="-60"/>
    </Node>
    <WriteState name="state" filename="double_pendulum.csv" energy="true"/>
</Node>
