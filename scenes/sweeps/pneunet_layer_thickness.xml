<?xml version="1.0"?>
<!-- How thick the PneuNet finger's stiff layer should be (docs/sweeps.md, docs/softrobots.md): 16
     variants of scenes/softrobots/pneunet_finger.xml, the layer (E 1500 kPa, the tutorial's) being
     the tetrahedra whose centre lies within t mm of the top of the tutorial's box (y = 28: its box
     is (-100, 28 - t, -8)-(-19, 28, 8); the tutorial's t is 5.5), from t = 0.5 to 28 mm (the whole
     height of the finger). Ranked by the tip's reach per kPa, the singular value of W_ea (one
     actuator, one row: |W_ea|, mm of tip height per kPa of cavity pressure). The coarse mesh (node
     layers at y = 30, 25, 23.25, 22, 19.5, ...) takes the layer in steps, so neighbouring thicknesses
     can select the same tetrahedra and rank equal. Measured: 0.339 mm/kPa at t = 0.5 (hardly a
     layer), 0.318 at 2, 0.276 at the tutorial's 5.5, 0.230 at 10, 0.182 with the whole finger at
     1500 kPa: the thinner the layer, the more the tip rises per kPa (a thicker one holds the shape).
     Run: build/bin/soro sweep scenes/sweeps/pneunet_layer_thickness.xml --jobs 2 -->
<Sweep name="pneunet_layer_thickness" scene="../softrobots/pneunet_finger.xml" generator="grid" seed="2026">
    <Parameter name="thickness" values="0.5 1 1.5 2 3 4 5 5.5 6 7 8 10 12 16 20 28"/>
    <Set path="Finger/stiffLayerBox.box" value="-100 {28 - thickness} -8 -19 28 8"/>
    <Rank metric="sv_max_W_ea" order="max" top="5"/>
</Sweep>
