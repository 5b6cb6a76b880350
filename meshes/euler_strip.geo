// A strip [0, L] x [0, b] in the plane z = 0 for Euler buckling (docs/benchmarks.md section 4):
// "left" is the edge x = 0, "right" the edge x = L, "sides" the long edges, "mid" the point
// (L/2, b/2) at midspan (embedded in the mesh), "strip" the surface.
L = 10;
b = 1;
h = 0.125;
Point(1) = {0, 0, 0, h};
Point(2) = {L, 0, 0, h};
Point(3) = {L, b, 0, h};
Point(4) = {0, b, 0, h};
Point(5) = {L / 2, b / 2, 0, h};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Point{5} In Surface{1};
Physical Curve("left") = {4};
Physical Curve("right") = {2};
Physical Curve("sides") = {1, 3};
Physical Point("mid") = {5};
Physical Surface("strip") = {1};
