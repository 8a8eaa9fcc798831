// A .geo with a syntax error (check_bad_input.py, case gmsh_syntax_error):
// the '}' missing on line 5 is found at line 6; vbe must report gmsh's
// message in one line.
Point(1) = {0, 0, 0};
Line(1) = {1, 2
Physical Curve(1) = {1};
