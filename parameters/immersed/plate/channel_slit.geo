// DFG channel 2.2 x 0.41 with a flat plate of chord c = 0.1 at 20 degrees, centred at
// (0.2, 0.2), as a body-fitted slit of thickness t (override with gmsh -setnumber t 0.001).
// Boundary ids (physical curves): 0 inlet, 1 outlet, 2 plate, 3 walls. All-quad mesh.
If (!Exists(t))
  t = 0.002;
EndIf
L = 2.2; H = 0.41; xc = 0.2; yc = 0.2; c = 0.1; a = 20 * Pi / 180;
h_far = 0.02; h_plate = 0.004;
Point(1) = {0, 0, 0, h_far};
Point(2) = {L, 0, 0, 2 * h_far};
Point(3) = {L, H, 0, 2 * h_far};
Point(4) = {0, H, 0, h_far};
ca = Cos(a); sa = Sin(a);
// plate corners: chord along (cos a, -sin a) (leading edge up-stream, nose up), thickness t
For k In {0:3}
  sx = (k == 0 || k == 3) ? -0.5 * c : 0.5 * c;
  sy = (k < 2) ? -0.5 * t : 0.5 * t;
  Point(10 + k) = {xc + sx * ca + sy * sa, yc - sx * sa + sy * ca, 0, h_plate};
EndFor
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Line(11) = {10, 11}; Line(12) = {11, 12}; Line(13) = {12, 13}; Line(14) = {13, 10};
Curve Loop(1) = {1, 2, 3, 4};
Curve Loop(2) = {11, 12, 13, 14};
Plane Surface(1) = {1, 2};
// refine towards the plate
Field[1] = Distance; Field[1].CurvesList = {11, 12, 13, 14};
Field[2] = Threshold; Field[2].InField = 1; Field[2].SizeMin = h_plate; Field[2].SizeMax = h_far;
Field[2].DistMin = 0.005; Field[2].DistMax = 0.1;
Background Field = 2;
Mesh.MeshSizeExtendFromBoundary = 0;
Physical Curve(0) = {4};
Physical Curve(1) = {2};
Physical Curve(2) = {11, 12, 13, 14};
Physical Curve(3) = {1, 3};
Physical Surface(1) = {1};
Recombine Surface {1};
Mesh.RecombinationAlgorithm = 1;
Mesh.SubdivisionAlgorithm = 1;
Mesh.MshFileVersion = 2.2;
