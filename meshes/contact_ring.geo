// A ring (a tyre in plane strain) for parameters/contact_ring_drop.prm,
// meshed by vbe at run time (doc/meshes.md): outer radius 0.1 m, inner
// radius 0.06 m, centred 0.15 m above the floor y = 0. The element size and
// the quadrilaterals come from the scene's Mesh entries (Mesh size,
// Mesh recombine); by hand the same mesh is
//   gmsh -2 -clmax 0.01 -setnumber Mesh.RecombineAll 1 -format msh22 \
//        contact_ring.geo -o contact_ring.msh
// Physical curves = boundary ids: 1 = outer circle, 2 = inner circle.
// Physical surface 1 = material id 1.
SetFactory("OpenCASCADE");
Disk(1) = {0, 0.15, 0, 0.1};
Disk(2) = {0, 0.15, 0, 0.06};
BooleanDifference{ Surface{1}; Delete; }{ Surface{2}; Delete; }

outer() = Boundary{ Surface{1}; };
Physical Curve(1) = {outer(0)};
Physical Curve(2) = {outer(1)};
Physical Surface(1) = {1};
