// A square skin [0, 1] x [0, 1] in the plane z = 0 with two blade stiffeners below it, along x at
// y = 1/3 and 2/3 and d = 0.06 deep (planes y = const, z from -d to 0): the stiffeners meet the
// skin at junction edges (three sheets at each). Groups: skin, stiffeners (surfaces), edges (the
// skin's boundary), ends (the stiffeners' edges at x = 0 and x = 1), center (the point (0.5,
// 0.5, 0)).
d = 0.06;
h = 0.05;
Point(1) = {0, 0, 0, h};
Point(2) = {1, 0, 0, h};
Point(3) = {1, 1 / 3, 0, h};
Point(4) = {1, 2 / 3, 0, h};
Point(5) = {1, 1, 0, h};
Point(6) = {0, 1, 0, h};
Point(7) = {0, 2 / 3, 0, h};
Point(8) = {0, 1 / 3, 0, h};
Point(9) = {0, 1 / 3, -d, h};
Point(10) = {1, 1 / 3, -d, h};
Point(11) = {0, 2 / 3, -d, h};
Point(12) = {1, 2 / 3, -d, h};
Point(13) = {0.5, 0.5, 0, h};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 5};
Line(5) = {5, 6};
Line(6) = {6, 7};
Line(7) = {7, 8};
Line(8) = {8, 1};
Line(9) = {8, 3}; // junction y = 1/3
Line(10) = {7, 4}; // junction y = 2/3
Line(11) = {8, 9};
Line(12) = {9, 10};
Line(13) = {10, 3};
Line(14) = {7, 11};
Line(15) = {11, 12};
Line(16) = {12, 4};
Curve Loop(1) = {1, 2, -9, 8};
Plane Surface(1) = {1};
Curve Loop(2) = {9, 3, -10, 7};
Plane Surface(2) = {2};
Point{13} In Surface{2};
Curve Loop(3) = {10, 4, 5, 6};
Plane Surface(3) = {3};
Curve Loop(4) = {11, 12, 13, -9};
Plane Surface(4) = {4};
Curve Loop(5) = {14, 15, 16, -10};
Plane Surface(5) = {5};
Physical Surface("skin") = {1, 2, 3};
Physical Surface("stiffeners") = {4, 5};
Physical Curve("edges") = {1, 2, 3, 4, 5, 6, 7, 8};
Physical Curve("ends") = {11, 13, 14, 16};
Physical Point("center") = {13};
