// soro Diamond robot: a cable-driven parallel soft robot of our own design, in the spirit of the
// robot of Zhang et al. 2016 (the SoftRobots "Diamond"). See docs/diamond.md.
// Units: mm. Authoring only (Gmsh >= 4.8, OpenCASCADE kernel): the build and the scenes read the
// committed diamond.msh, regenerated with
//   gmsh -3 -format msh22 diamond.geo -o diamond.msh
// Every parameter below can be overridden on the command line (-setnumber name value).
//
// Shape: a solid base column on the axis (clamped in the scenes), four legs (north +y, west -x,
// south -y, east +x) and a top hub. Each leg is two straight, tapered beams of rectangular section
// joined at a chamfered knee: a lower beam from the base out and up to the knee, an upper beam
// from the knee in and up to the hub, a vertical cylinder on the axis that holds the effector point
// (0, 0, 125). In every vertical plane through two opposite legs the robot outlines a diamond.
//
// The cables (in the scenes, not in the mesh) run from the knee centres (0, +-kneeR, kneeZ),
// (+-kneeR, 0, kneeZ) down to pull points near the bottom of the base column, well below the
// lower beams: their tension bends the lower beam down instead of pushing along it (a cable along
// the lower beam buckles it, and pulls the knee in, which tips the top away from the pulled leg).
// That is why the column is tall and the lower beams leave it high up.
//
// Mesh quality: adjacent faces must not meet at grazing angles or within a few mm (Gmsh then makes
// slivers). The checks below stop the script when a parameter set breaks one of those rules.

SetFactory("OpenCASCADE");

// ---- parameters (mm) ---------------------------------------------------------------------------
// base column (on the axis, clamped in the scenes)
If (!Exists(baseHalf))       baseHalf       = 15;  EndIf // half width in x and y
If (!Exists(baseBottom))     baseBottom     = -40; EndIf // bottom face z
If (!Exists(baseTop))        baseTop        = 45;  EndIf // top face z
// legs (the leg angles follow from the three centre-line points: root, knee, top)
If (!Exists(rootZ))          rootZ          = 20;  EndIf // lower beam centre line starts at (0, 0, rootZ)
If (!Exists(kneeR))          kneeR          = 90;  EndIf // knee centre: distance from the axis
If (!Exists(kneeZ))          kneeZ          = 45;  EndIf // knee centre: height
If (!Exists(topZ))           topZ           = 118; EndIf // upper beam centre line ends at (0, 0, topZ)
If (!Exists(legWidth))       legWidth       = 20;  EndIf // beam width (horizontal, across the leg)
If (!Exists(lowerRootThick)) lowerRootThick = 22;  EndIf // lower beam thickness at the root
If (!Exists(lowerThick))     lowerThick     = 18;  EndIf // lower beam thickness at the knee
If (!Exists(upperThick))     upperThick     = 20;  EndIf // upper beam thickness at the knee
If (!Exists(upperTopThick))  upperTopThick  = 16;  EndIf // upper beam thickness at the top
If (!Exists(kneeOut))        kneeOut        = 8;   EndIf // outer knee chamfer: distance from the knee centre
// top hub (vertical cylinder on the axis, holds the effector point (0, 0, 125))
If (!Exists(hubRadius))      hubRadius      = 20;  EndIf
If (!Exists(hubBottom))      hubBottom      = 81;  EndIf
If (!Exists(hubTop))         hubTop         = 131; EndIf
// mesh
If (!Exists(h))              h              = 6.8; EndIf // target element size (minimum 0.6 h)

// ---- one leg (north, +y): its outline in the yz-plane, extruded across x ----------------------
// Centre lines (coordinates (y, z)): lower beam R = (0, rootZ) -> knee K = (kneeR, kneeZ), upper
// beam K -> T = (0, topZ). The beams taper linearly between their end thicknesses (measured
// across the centre line). The outline follows the four faces of the two beams, is cut by y = 0
// (inside the base and inside the hub) and has its outer knee corner chamfered at kneeOut from K.
L1 = Sqrt(kneeR^2 + (kneeZ - rootZ)^2); d1y = kneeR / L1; d1z = (kneeZ - rootZ) / L1;
n1y = -d1z; n1z = d1y;                       // normal of the lower beam, towards its upper face
L2 = Sqrt(kneeR^2 + (topZ - kneeZ)^2); d2y = -kneeR / L2; d2z = (topZ - kneeZ) / L2;
n2y = d2z; n2z = -d2y;                       // normal of the upper beam, towards its upper face
// face lines P + s e: 1 lower face and 2 upper face of the lower beam, 3 upper face and 4 lower
// face of the upper beam
P1y = -n1y * lowerRootThick / 2; P1z = rootZ - n1z * lowerRootThick / 2;
e1y = kneeR - n1y * lowerThick / 2 - P1y; e1z = kneeZ - n1z * lowerThick / 2 - P1z;
P2y = n1y * lowerRootThick / 2; P2z = rootZ + n1z * lowerRootThick / 2;
e2y = kneeR + n1y * lowerThick / 2 - P2y; e2z = kneeZ + n1z * lowerThick / 2 - P2z;
P3y = kneeR + n2y * upperThick / 2; P3z = kneeZ + n2z * upperThick / 2;
e3y = n2y * upperTopThick / 2 - P3y; e3z = topZ + n2z * upperTopThick / 2 - P3z;
P4y = kneeR - n2y * upperThick / 2; P4z = kneeZ - n2z * upperThick / 2;
e4y = -n2y * upperTopThick / 2 - P4y; e4z = topZ - n2z * upperTopThick / 2 - P4z;
// outward bisector of the knee; the chamfer is the line (X - K).b = kneeOut
by = -n1y + n2y; bz = -n1z + n2z; bn = Sqrt(by^2 + bz^2); by /= bn; bz /= bn;
s = -P1y / e1y; Ay = 0; Az = P1z + s * e1z;
s = (kneeOut - ((P1y - kneeR) * by + (P1z - kneeZ) * bz)) / (e1y * by + e1z * bz);
By = P1y + s * e1y; Bz = P1z + s * e1z;
s = (kneeOut - ((P3y - kneeR) * by + (P3z - kneeZ) * bz)) / (e3y * by + e3z * bz);
Cy = P3y + s * e3y; Cz = P3z + s * e3z;
s = -P3y / e3y; Dy = 0; Dz = P3z + s * e3z;
s = -P4y / e4y; Ey = 0; Ez = P4z + s * e4z;
// inner corner: P2 + s e2 = P4 + r e4, s = cross(P4 - P2, e4) / cross(e2, e4)
s = ((P4y - P2y) * e4z - (P4z - P2z) * e4y) / (e2y * e4z - e2z * e4y);
Fy = P2y + s * e2y; Fz = P2z + s * e2z;
s = -P2y / e2y; Gy = 0; Gz = P2z + s * e2z;

// ---- checks: where the legs meet the base and the hub, faces stay apart ------------------------
// the lower beam's faces where it leaves the base (y = baseHalf), and the upper beam's faces where
// it enters the hub (y = hubRadius)
lowAtBase = P1z + (baseHalf - P1y) / e1y * e1z; upAtBase = P2z + (baseHalf - P2y) / e2y * e2z;
lowAtHub = P4z + (hubRadius - P4y) / e4y * e4z; upAtHub = P3z + (hubRadius - P3y) / e3y * e3z;
gap = 0.6 * h;  // smallest distance between faces (the smallest element size)
If (baseTop - upAtBase < gap || lowAtBase - baseBottom < gap)
  Error("diamond.geo: the lower beam leaves the base face at z = %g..%g: keep it %g mm inside baseBottom..baseTop = %g..%g",
        lowAtBase, upAtBase, gap, baseBottom, baseTop);
  Abort;
EndIf
If (lowAtHub - hubBottom < gap || hubTop - upAtHub < gap)
  Error("diamond.geo: the upper beam enters the hub at z = %g..%g: keep it %g mm inside hubBottom..hubTop = %g..%g",
        lowAtHub, upAtHub, gap, hubBottom, hubTop);
  Abort;
EndIf
// neighbouring legs cross inside the hub at (legWidth/2, legWidth/2): well inside its cylinder;
// the legs' side faces well inside the base's side faces
If (hubRadius - legWidth / Sqrt(2) < gap || 2 * baseHalf - legWidth < 2 * gap)
  Error("diamond.geo: legWidth = %g is too close to 2 baseHalf = %g or to hubRadius Sqrt(2) = %g", legWidth, 2 * baseHalf,
        hubRadius * Sqrt(2));
  Abort;
EndIf

x0 = -legWidth / 2;
p = newp;
Point(p)     = {x0, Ay, Az}; Point(p + 1) = {x0, By, Bz}; Point(p + 2) = {x0, Cy, Cz};
Point(p + 3) = {x0, Dy, Dz}; Point(p + 4) = {x0, Ey, Ez}; Point(p + 5) = {x0, Fy, Fz};
Point(p + 6) = {x0, Gy, Gz};
l = newl;
For i In {0:6}
  Line(l + i) = {p + i, p + (i + 1) % 7};
EndFor
cl = newll; Curve Loop(cl) = {l:l + 6};
sf = news; Plane Surface(sf) = {cl};
ext[] = Extrude {legWidth, 0, 0} { Surface{sf}; };
north[] = {ext[1]};

// ---- the four legs, the base and the hub ------------------------------------------------------
west[]  = Rotate {{0, 0, 1}, {0, 0, 0}, Pi / 2}   { Duplicata { Volume{north[]}; } };
south[] = Rotate {{0, 0, 1}, {0, 0, 0}, Pi}       { Duplicata { Volume{north[]}; } };
east[]  = Rotate {{0, 0, 1}, {0, 0, 0}, 3 * Pi / 2} { Duplicata { Volume{north[]}; } };

base = newv;
Box(base) = {-baseHalf, -baseHalf, baseBottom, 2 * baseHalf, 2 * baseHalf, baseTop - baseBottom};
hub = newv;
Cylinder(hub) = {0, 0, hubBottom, 0, 0, hubTop - hubBottom, hubRadius};

robot[] = BooleanUnion{ Volume{base}; Delete; }{ Volume{north[], west[], south[], east[], hub}; Delete; };

// ---- mesh ---------------------------------------------------------------------------------------
Mesh.CharacteristicLengthMin = 0.6 * h;
Mesh.CharacteristicLengthMax = h;
Mesh.CharacteristicLengthFromCurvature = 0;
Mesh.CharacteristicLengthExtendFromBoundary = 1;
Mesh.Algorithm = 6;        // Frontal-Delaunay (surfaces)
Mesh.Algorithm3D = 1;      // Delaunay
Mesh.Optimize = 1;
// (Mesh.OptimizeNetgen: not compiled in Debian's Gmsh 4.8)
Mesh.OptimizeThreshold = 0.3;
Mesh.RandomSeed = 1;
// only the volume is a physical group, so only the tetrahedra are written
Physical Volume("diamond", 1) = {robot[]};
