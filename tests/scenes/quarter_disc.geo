// A quarter disc of radius 1 m (area pi / 4), for the curved geometry test
// (tests/scenes/check_curved_geometry.py): meshed at run time with the
// scene's Mesh size, element order and recombination.
Point(1) = {0, 0, 0};
Point(2) = {1, 0, 0};
Point(3) = {0, 1, 0};
Line(1) = {1, 2};
Circle(2) = {2, 1, 3};
Line(3) = {3, 1};
Curve Loop(1) = {1, 2, 3};
Plane Surface(1) = {1};
Physical Curve(1) = {1};    // y = 0
Physical Curve(2) = {3};    // x = 0
Physical Curve(3) = {2};    // the arc
Physical Surface(1) = {1};  // material id 1
