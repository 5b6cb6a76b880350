// Scordelis-Lo roof, quarter model (docs/benchmarks.md section 2): cylinder of radius R = 25 about
// the y axis, crown at z = R, half-angle 40 degrees, length L = 50; the quarter spans the crown
// line x = 0 to the free edge at 40 degrees, and the diaphragm y = 0 to the midspan y = L/2.
// Groups: diaphragm (y = 0), midspan (y = L/2, symmetry), crown (x = 0, symmetry), free (the
// straight free edge), free_mid (the midpoint of the free edge: the reference point), roof.
R = 25;
L = 50;
phi = 40 * Pi / 180;
h = 1.0;
Point(1) = {0, 0, 0, h};
Point(2) = {0, 0, R, h};
Point(3) = {R * Sin(phi), 0, R * Cos(phi), h};
Circle(1) = {2, 1, 3};
out[] = Extrude {0, L / 2, 0} { Curve{1}; };
eps = 1e-6;
Physical Curve("diaphragm") = {1};
Physical Curve("midspan") = {out[0]};
Physical Curve("crown") = Curve In BoundingBox {-eps, -eps, R - eps, eps, L / 2 + eps, R + eps};
Physical Curve("free") = Curve In BoundingBox {R * Sin(phi) - eps, -eps, R * Cos(phi) - eps, R * Sin(phi) + eps, L / 2 + eps, R * Cos(phi) + eps};
Physical Point("free_mid") = Point In BoundingBox {R * Sin(phi) - eps, L / 2 - eps, R * Cos(phi) - eps, R * Sin(phi) + eps, L / 2 + eps, R * Cos(phi) + eps};
Physical Surface("roof") = {out[1]};
