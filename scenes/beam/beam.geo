// Cantilever beam 100 x 10 x 10 mm (x along the beam, clamped face at x = 0, tip at x = 100).
// Units: mm. Authoring only (Gmsh 4.8): the build and the tests read the committed .msh files.
// The element size h (mm) is a parameter; the committed meshes are
//   gmsh -3 -format msh22 -setnumber h 5   beam.geo -o beam_coarse.msh
//   gmsh -3 -format msh22 -setnumber h 2.5 beam.geo -o beam_medium.msh
//   gmsh -3 -format msh22 -setnumber h 1.6 beam.geo -o beam_fine.msh
// The scenes of this folder use beam_medium.msh (the default h = 2.5) or, for the dynamic
// validation, beam_coarse.msh.
// Unstructured linear tetrahedra (Delaunay); only the volume is a physical group, so only the
// tetrahedra are written.
If (!Exists(h))
  h = 2.5;
EndIf
L = 100; W = 10; H = 10;
Mesh.CharacteristicLengthMin = h;
Mesh.CharacteristicLengthMax = h;
Mesh.Algorithm3D = 1;   // Delaunay
Mesh.Optimize = 1;
Mesh.RandomSeed = 1;
Point(1) = {0, 0, 0, h}; Point(2) = {L, 0, 0, h}; Point(3) = {L, W, 0, h}; Point(4) = {0, W, 0, h};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
out[] = Extrude {0, 0, H} { Surface{1}; };
Physical Volume("beam", 1) = {out[1]};
