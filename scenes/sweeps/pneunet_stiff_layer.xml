<?xml version="1.0"?>
<!-- How stiff the PneuNet finger's stiff layer should be (docs/sweeps.md, docs/softrobots.md): 16
     variants of scenes/softrobots/pneunet_finger.xml, the layer's Young's modulus from 500 kPa (as
     soft as the rest: no layer) to 96000 kPa (1500: the tutorial's). Ranked by the tip's reach per kPa
     at rest: the singular value of W_ea (one actuator, one row: |W_ea|, mm of tip height per kPa of
     cavity pressure). Measured: 0.306 mm/kPa without a
     layer (500), 0.276 with the tutorial's (1500), 0.166 at 24000, 0.149 at 96000 (levelling off): on this mesh the layer adds
     more bending stiffness than it turns the chambers' stretch into curl, so the reach per kPa
     falls as it stiffens (what it buys is a finger that holds its shape under load).
     Run: build/bin/soro sweep scenes/sweeps/pneunet_stiff_layer.xml --jobs 2 -->
<Sweep name="pneunet_stiff_layer" scene="../softrobots/pneunet_finger.xml" generator="grid" seed="2026">
    <Parameter name="layerModulus" values="500 750 1000 1500 2000 3000 4000 6000 8000 12000 16000 24000 32000 48000 64000 96000"/>
    <Set path="Finger/StiffLayer/fem.youngModulus" value="{layerModulus}"/>
    <Rank metric="sv_max_W_ea" order="max" top="5"/>
</Sweep>
