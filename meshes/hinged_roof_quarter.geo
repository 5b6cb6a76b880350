// Hinged cylindrical roof under a central point load (Sze, Liu & Lo 2004, section 3.8;
// docs/benchmarks.md section 4), quarter model: cylinder of radius R = 2540 about the y axis,
// crown at z = R, half-angle 0.1 rad, length 508 along y. The quarter spans the crown line x = 0
// (symmetry) to the straight edge at 0.1 rad (hinged), and the free curved edge y = 0 to the
// midspan y = 254 (symmetry). Groups: crown (x = 0), midspan (y = 254), hinged (the straight
// edge), free (the curved edge y = 0), center (the crown point at midspan, where the load acts),
// roof.
R = 2540;
L = 508;
phi = 0.1;
h = 8;
Point(1) = {0, 0, 0, h};
Point(2) = {0, 0, R, h};
Point(3) = {R * Sin(phi), 0, R * Cos(phi), h};
Circle(1) = {2, 1, 3};
out[] = Extrude {0, L / 2, 0} { Curve{1}; };
eps = 1e-3;
Physical Curve("free") = {1};
Physical Curve("midspan") = {out[0]};
Physical Curve("crown") = Curve In BoundingBox {-eps, -eps, R - eps, eps, L / 2 + eps, R + eps};
Physical Curve("hinged") = Curve In BoundingBox {R * Sin(phi) - eps, -eps, R * Cos(phi) - eps, R * Sin(phi) + eps, L / 2 + eps, R * Cos(phi) + eps};
Physical Point("center") = Point In BoundingBox {-eps, L / 2 - eps, R - eps, eps, L / 2 + eps, R + eps};
Physical Surface("roof") = {out[1]};
