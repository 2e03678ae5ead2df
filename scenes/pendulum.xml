<?xml version="1.0"?>
<!-- A simple pendulum: a 1 kg point mass on a massless 500 mm rod, swinging about the World y axis.
     Units: mm, kg, s (forces in mN); gravity 0 0 -9810 mm/s^2. Small-angle period 2*pi*sqrt(L/g) = 1.4185 s. -->
<Node name="root" gravity="0 0 -9810" dt="0.01">
    <MultibodyIntegrator method="RungeKuttaMerson" accuracy="1e-8"/>
    <Node name="Pendulum">
        <RigidBody name="bob" mass="1" inertia="0 0 0" position="0 0 -500"/>
        <PinJoint name="hinge" child="@bob" location="0 0 500" axis="0 1 0" angle="5"/>
    </Node>
    <WriteState name="state" filename="pendulum.csv" energy="true"/>
</Node>
