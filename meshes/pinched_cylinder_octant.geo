// Pinched cylinder with rigid end diaphragms (docs/benchmarks.md section 2), octant model: radius
// R = 300 about the y axis, length L = 600; the octant spans the angle from the top generator
// (x = 0, z = R) to the side generator (x = R, z = 0), and y from the midsection y = 0 to the
// diaphragm y = L/2. Groups: diaphragm (y = L/2), mid (y = 0), top (x = 0 line), side (z = 0
// line), load (the point (0, 0, R) under the pinching load), shell.
R = 300;
L = 600;
h = 10;
Point(1) = {0, 0, 0, h};
Point(2) = {0, 0, R, h};
Point(3) = {R, 0, 0, h};
Circle(1) = {2, 1, 3};
out[] = Extrude {0, L / 2, 0} { Curve{1}; };
eps = 1e-6;
Physical Curve("mid") = {1};
Physical Curve("diaphragm") = {out[0]};
Physical Curve("top") = Curve In BoundingBox {-eps, -eps, R - eps, eps, L / 2 + eps, R + eps};
Physical Curve("side") = Curve In BoundingBox {R - eps, -eps, -eps, R + eps, L / 2 + eps, eps};
Physical Point("load") = {2};
Physical Surface("shell") = {out[1]};
