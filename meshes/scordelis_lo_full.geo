// Scordelis-Lo roof, full model (no symmetry planes): both curved ends on diaphragms
// ("diaphragm" at y = 0, "diaphragm2" at y = L). Used to check the symmetry supports of the
// quarter model (meshes/scordelis_lo_quarter.geo).
R = 25;
L = 50;
phi = 40 * Pi / 180;
h = 1.0;
Point(1) = {0, 0, 0, h};
Point(2) = {-R * Sin(phi), 0, R * Cos(phi), h};
Point(3) = {0, 0, R, h};
Point(4) = {R * Sin(phi), 0, R * Cos(phi), h};
Circle(1) = {2, 1, 3};
Circle(2) = {3, 1, 4};
a[] = Extrude {0, L / 2, 0} { Curve{1, 2}; };
b[] = Extrude {0, L / 2, 0} { Curve{a[0], a[4]}; };
eps = 1e-6;
Physical Curve("diaphragm") = Curve In BoundingBox {-R, -eps, 0, R, eps, 2*R};
Physical Curve("diaphragm2") = Curve In BoundingBox {-R, L-eps, 0, R, L+eps, 2*R};
Physical Surface("roof") = {a[1], a[5], b[1], b[5]};
