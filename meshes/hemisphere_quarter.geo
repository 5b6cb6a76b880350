// Pinched hemisphere with an 18 degree hole (docs/benchmarks.md section 2), quarter model: sphere
// of radius R = 10 about the origin, polar angle from 18 degrees (the hole's edge) to 90 degrees
// (the free equator z = 0), azimuth from 0 (plane y = 0) to 90 degrees (plane x = 0).
// Groups: sym_y (the meridian in y = 0), sym_x (the meridian in x = 0), equator, hole,
// load_x (the point (R, 0, 0)), load_y (the point (0, R, 0)), shell.
R = 10;
hole = 18 * Pi / 180;
h = 0.5;
zc = R * Cos(hole);
rc = R * Sin(hole);
Point(1) = {0, 0, 0, h};
Point(2) = {R, 0, 0, h};
Point(3) = {0, R, 0, h};
Point(4) = {rc, 0, zc, h};
Point(5) = {0, rc, zc, h};
Point(6) = {0, 0, zc, h};
Circle(1) = {2, 1, 3};   // equator
Circle(2) = {3, 1, 5};   // meridian in x = 0
Circle(3) = {5, 6, 4};   // hole edge (a parallel)
Circle(4) = {4, 1, 2};   // meridian in y = 0
Curve Loop(1) = {1, 2, 3, 4};
Surface(1) = {1} In Sphere {1};
Physical Curve("equator") = {1};
Physical Curve("sym_x") = {2};
Physical Curve("hole") = {3};
Physical Curve("sym_y") = {4};
Physical Point("load_x") = {2};
Physical Point("load_y") = {3};
Physical Surface("shell") = {1};
