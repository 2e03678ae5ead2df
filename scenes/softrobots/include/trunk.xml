<?xml version="1.0"?>
<!-- The SoftRobots Trunk (an elephant-trunk arm) in soro's vocabulary, from the published set-up of
     the SoftRobots tutorial (facts in ../shared/data/softrobots-trunk/README.md): its mesh (709
     nodes, 1972 tetrahedra, read from the reference data outside the repository), SOFA's
     TetrahedronFEMForceField "large" with E = 450 kPa, nu = 0.45, 42 g, the base fixed in the box
     (-20,-20,0)-(20,20,20), eight cables and the effector point at the tip (0, 0, 195).
     Cables (CableConstraint hasPullPoint="false": the first point, at the base, is the pulled end):
     with l1 = 10, l2 = 2, L = 195 and d = (0, l2 - l1, L)/|(0, l2 - l1, L)|, cable i = 0..3 is
     rotated by 1.57 i rad (as the tutorial: not pi/2) about +z; its first point is (0, l1, 0), then
     for k = 0, 2, ..., the points (0, d_y 17.5 k/2 + l1, d_z 17.5 k/2 + 21) and the same at + 27:
     "long" L0..L3 k up to 18 (21 points, 70 mm stroke), "short" S0..S3 k up to 8 (11 points of
     which the first 10 are used, 40 mm stroke). One-sided (minForce 0), 1 mm of travel per sample.
     Commands: the Values pullL0 ... pullS3 (mm of shortening) of the including scene.
     A Group: included into the body's node by trunk_dynamic.xml, which adds the solvers. Units mm, kg, s (mN, kPa). -->
<Group>
    <MeshVTKLoader name="loader" filename="../../../../shared/data/softrobots-trunk/trunk.vtk"/>
    <MeshTopology name="topology" src="@loader"/>
    <MechanicalObject name="dofs" src="@loader"/>
    <TetrahedronFEMForceField name="fem" method="large" youngModulus="450" poissonRatio="0.45"/>
    <UniformMass name="mass" totalMass="0.042"/>
    <BoxROI name="base" box="-20 -20 0 20 20 20"/>
    <FixedConstraint name="fixed" indices="@base.indices"/>
    <Node name="L0">
        <MechanicalObject name="points" position="0 10 0  0 10 21  0 10 27  0 9.282655 38.485291  0 9.282655 44.485291  0 8.565309 55.970583  0 8.565309 61.970583  0 7.847964 73.455874  0 7.847964 79.455874  0 7.130619 90.941166  0 7.130619 96.941166  0 6.413274 108.426457  0 6.413274 114.426457  0 5.695928 125.911748  0 5.695928 131.911748  0 4.978583 143.39704  0 4.978583 149.39704  0 4.261238 160.882331  0 4.261238 166.882331  0 3.543892 178.367623  0 3.543892 184.367623"/>
        <CableConstraint name="cable" hasPullPoint="false" value="@pullL0.value" maxPositiveDisp="70" maxDispVariation="1"/>
        <BarycentricMapping/>
    </Node>
    <Node name="L1">
        <MechanicalObject name="points" position="-9.999997 0.007963 0  -9.999997 0.007963 21  -9.999997 0.007963 27  -9.282652 0.007392 38.485291  -9.282652 0.007392 44.485291  -8.565307 0.006821 55.970583  -8.565307 0.006821 61.970583  -7.847962 0.00625 73.455874  -7.847962 0.00625 79.455874  -7.130617 0.005678 90.941166  -7.130617 0.005678 96.941166  -6.413272 0.005107 108.426457  -6.413272 0.005107 114.426457  -5.695926 0.004536 125.911748  -5.695926 0.004536 131.911748  -4.978581 0.003965 143.39704  -4.978581 0.003965 149.39704  -4.261236 0.003393 160.882331  -4.261236 0.003393 166.882331  -3.543891 0.002822 178.367623  -3.543891 0.002822 184.367623"/>
        <CableConstraint name="cable" hasPullPoint="false" value="@pullL1.value" maxPositiveDisp="70" maxDispVariation="1"/>
        <BarycentricMapping/>
    </Node>
    <Node name="L2">
        <MechanicalObject name="points" position="-0.015927 -9.999987 0  -0.015927 -9.999987 21  -0.015927 -9.999987 27  -0.014784 -9.282643 38.485291  -0.014784 -9.282643 44.485291  -0.013642 -8.565299 55.970583  -0.013642 -8.565299 61.970583  -0.012499 -7.847954 73.455874  -0.012499 -7.847954 79.455874  -0.011357 -7.13061 90.941166  -0.011357 -7.13061 96.941166  -0.010214 -6.413265 108.426457  -0.010214 -6.413265 114.426457  -0.009072 -5.695921 125.911748  -0.009072 -5.695921 131.911748  -0.007929 -4.978577 143.39704  -0.007929 -4.978577 149.39704  -0.006787 -4.261232 160.882331  -0.006787 -4.261232 166.882331  -0.005644 -3.543888 178.367623  -0.005644 -3.543888 184.367623"/>
        <CableConstraint name="cable" hasPullPoint="false" value="@pullL2.value" maxPositiveDisp="70" maxDispVariation="1"/>
        <BarycentricMapping/>
    </Node>
    <Node name="L3">
        <MechanicalObject name="points" position="9.999971 -0.02389 0  9.999971 -0.02389 21  9.999971 -0.02389 27  9.282628 -0.022176 38.485291  9.282628 -0.022176 44.485291  8.565285 -0.020462 55.970583  8.565285 -0.020462 61.970583  7.847942 -0.018749 73.455874  7.847942 -0.018749 79.455874  7.130598 -0.017035 90.941166  7.130598 -0.017035 96.941166  6.413255 -0.015321 108.426457  6.413255 -0.015321 114.426457  5.695912 -0.013607 125.911748  5.695912 -0.013607 131.911748  4.978569 -0.011894 143.39704  4.978569 -0.011894 149.39704  4.261226 -0.01018 160.882331  4.261226 -0.01018 166.882331  3.543882 -0.008466 178.367623  3.543882 -0.008466 184.367623"/>
        <CableConstraint name="cable" hasPullPoint="false" value="@pullL3.value" maxPositiveDisp="70" maxDispVariation="1"/>
        <BarycentricMapping/>
    </Node>
    <Node name="S0">
        <MechanicalObject name="points" position="0 10 0  0 10 21  0 10 27  0 9.282655 38.485291  0 9.282655 44.485291  0 8.565309 55.970583  0 8.565309 61.970583  0 7.847964 73.455874  0 7.847964 79.455874  0 7.130619 90.941166  0 7.130619 96.941166"/>
        <CableConstraint name="cable" hasPullPoint="false" indices="0 1 2 3 4 5 6 7 8 9" value="@pullS0.value" maxPositiveDisp="40" maxDispVariation="1"/>
        <BarycentricMapping/>
    </Node>
    <Node name="S1">
        <MechanicalObject name="points" position="-9.999997 0.007963 0  -9.999997 0.007963 21  -9.999997 0.007963 27  -9.282652 0.007392 38.485291  -9.282652 0.007392 44.485291  -8.565307 0.006821 55.970583  -8.565307 0.006821 61.970583  -7.847962 0.00625 73.455874  -7.847962 0.00625 79.455874  -7.130617 0.005678 90.941166  -7.130617 0.005678 96.941166"/>
        <CableConstraint name="cable" hasPullPoint="false" indices="0 1 2 3 4 5 6 7 8 9" value="@pullS1.value" maxPositiveDisp="40" maxDispVariation="1"/>
        <BarycentricMapping/>
    </Node>
    <Node name="S2">
        <MechanicalObject name="points" position="-0.015927 -9.999987 0  -0.015927 -9.999987 21  -0.015927 -9.999987 27  -0.014784 -9.282643 38.485291  -0.014784 -9.282643 44.485291  -0.013642 -8.565299 55.970583  -0.013642 -8.565299 61.970583  -0.012499 -7.847954 73.455874  -0.012499 -7.847954 79.455874  -0.011357 -7.13061 90.941166  -0.011357 -7.13061 96.941166"/>
        <CableConstraint name="cable" hasPullPoint="false" indices="0 1 2 3 4 5 6 7 8 9" value="@pullS2.value" maxPositiveDisp="40" maxDispVariation="1"/>
        <BarycentricMapping/>
    </Node>
    <Node name="S3">
        <MechanicalObject name="points" position="9.999971 -0.02389 0  9.999971 -0.02389 21  9.999971 -0.02389 27  9.282628 -0.022176 38.485291  9.282628 -0.022176 44.485291  8.565285 -0.020462 55.970583  8.565285 -0.020462 61.970583  7.847942 -0.018749 73.455874  7.847942 -0.018749 79.455874  7.130598 -0.017035 90.941166  7.130598 -0.017035 96.941166"/>
        <CableConstraint name="cable" hasPullPoint="false" indices="0 1 2 3 4 5 6 7 8 9" value="@pullS3.value" maxPositiveDisp="40" maxDispVariation="1"/>
        <BarycentricMapping/>
    </Node>
    <Node name="Effector">
        <MechanicalObject name="points" position="0 0 195"/>
        <PositionEffector name="tip" effectorGoal="0 0 195"/>
        <BarycentricMapping/>
        <WriteState name="tipState" filename="trunk_tip.csv"/>
    </Node>
</Group>
