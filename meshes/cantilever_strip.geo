// Cantilever strip [0, L] x [0, b], L = 10, b = 1 (docs/benchmarks.md section 3, end shear):
// "clamp" is the edge x = 0, "tip" the edge x = L, "tip_mid" the point (L, b/2, 0).
L = 10;
b = 1;
h = 0.25;
Point(1) = {0, 0, 0, h};
Point(2) = {L, 0, 0, h};
Point(3) = {L, b / 2, 0, h};
Point(4) = {L, b, 0, h};
Point(5) = {0, b, 0, h};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 5};
Line(5) = {5, 1};
Curve Loop(1) = {1, 2, 3, 4, 5};
Plane Surface(1) = {1};
Physical Curve("clamp") = {5};
Physical Curve("tip") = {2, 3};
Physical Point("tip_mid") = {3};
Physical Surface("strip") = {1};
