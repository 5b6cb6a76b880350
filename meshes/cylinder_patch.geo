// A cylindrical shell patch: radius R, opening half-angle a, length L along y; curved edges
// at y = 0 ("arc0") and y = L ("arc1"), straight edges at x = -R sin a ("side0") and
// x = +R sin a ("side1"); "crown" is the point (0, L/2, R) on the top generator.
R = 1.0;
a = 0.5;
L = 1.0;
h = 0.2;
Point(1) = {0, 0, 0, h};
Point(2) = {-R * Sin(a), 0, R * Cos(a), h};
Point(3) = {0, 0, R, h};
Point(4) = {R * Sin(a), 0, R * Cos(a), h};
Circle(1) = {2, 1, 3};
Circle(2) = {3, 1, 4};
e1[] = Extrude {0, L / 2, 0} { Curve{1, 2}; };
e2[] = Extrude {0, L / 2, 0} { Curve{e1[0], e1[4]}; };
Physical Curve("arc0") = {1, 2};
Physical Curve("arc1") = {e2[0], e2[4]};
s0[] = Curve In BoundingBox {-R * Sin(a) - 1e-6, -1e-6, -2 * R, -R * Sin(a) + 1e-6, L + 1e-6, 2 * R};
s1[] = Curve In BoundingBox {R * Sin(a) - 1e-6, -1e-6, -2 * R, R * Sin(a) + 1e-6, L + 1e-6, 2 * R};
Physical Curve("side0") = {s0[]};
Physical Curve("side1") = {s1[]};
Physical Surface("shell") = {e1[1], e1[5], e2[1], e2[5]};
crown[] = Point In BoundingBox {-1e-3, L / 2 - 1e-3, R - 1e-3, 1e-3, L / 2 + 1e-3, R + 1e-3};
Physical Point("crown") = {crown[]};
