// A shallow clamped arch (issue 25's snap-through scene,
// parameters/shallow_arch.prm): span L = 1 m, mid-surface the parabola
// y = 4 e x (L - x) / L^2 with rise e, thickness t = 0.01 m measured
// vertically (shallow-arch theory's sections). NX x NY quadrilaterals:
// column i spans x_i .. x_{i+1}, x_i = i L / NX, its nodes exactly on
// the parabola offset by -t/2 + j t / NY (every column a transfinite
// patch, so the mesh is structured and symmetric about x = L/2).
// Physical curves = boundary ids: 1 = end x = 0, 2 = end x = L (both
// clamped), 3 = top face (loaded), 4 = bottom face.
// Physical surface 1 = material id 1.
// Rise e = 6 r with r = t / sqrt(12) by default (a limit point before any
// asymmetric bifurcation, doc/stability.md):
//   gmsh -2 -format msh22 shallow_arch.geo -o shallow_arch.msh
If (!Exists(NX))
  NX = 200;
EndIf
If (!Exists(NY))
  NY = 2;
EndIf
If (!Exists(RISE))
  RISE = 6 * 0.01 / Sqrt(12);
EndIf
L = 1;
T = 0.01;

For i In {0:NX}
  x = i * L / NX;
  y = 4 * RISE * x * (L - x) / L^2;
  Point(1 + i) = {x, y - T / 2, 0};
  Point(100001 + i) = {x, y + T / 2, 0};
  Line(1 + i) = {1 + i, 100001 + i}; // vertical section i
  Transfinite Curve{1 + i} = NY + 1;
EndFor
top[] = {};
bottom[] = {};
For i In {0:NX - 1}
  Line(100001 + i) = {1 + i, 2 + i};           // bottom edge of column i
  Line(200001 + i) = {100001 + i, 100002 + i}; // top edge of column i
  Transfinite Curve{100001 + i, 200001 + i} = 2;
  Curve Loop(1 + i) = {100001 + i, 2 + i, -(200001 + i), -(1 + i)};
  Plane Surface(1 + i) = {1 + i};
  Transfinite Surface{1 + i};
  Recombine Surface{1 + i};
  bottom[] += {100001 + i};
  top[] += {200001 + i};
EndFor

Physical Curve(1) = {1};
Physical Curve(2) = {1 + NX};
Physical Curve(3) = {top[]};
Physical Curve(4) = {bottom[]};
Physical Surface(1) = {1:NX};
