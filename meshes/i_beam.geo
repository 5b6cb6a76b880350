// An I-beam cantilever along x, its flanges and web meshed as surfaces meeting at junction edges
// (three sheets at each): depth h between the flanges' mid-surfaces (z = +-h/2), flange width bf
// (y from -bf/2 to bf/2), length L, the web in the plane y = e. Groups: root (every edge at
// x = 0), tip_web (the web's edge at x = L), junctions (the two junction lines), flange_top,
// flange_bottom, web (surfaces).
L = 10;
h = 0.5;
bf = 0.4;
lc = 0.05;
e = 0;
// The two junction lines (y = e, z = +-h/2) and the flanges' edges.
Point(1) = {0, -bf / 2, h / 2, lc};
Point(2) = {0, e, h / 2, lc};
Point(3) = {0, bf / 2, h / 2, lc};
Point(4) = {0, -bf / 2, -h / 2, lc};
Point(5) = {0, e, -h / 2, lc};
Point(6) = {0, bf / 2, -h / 2, lc};
Point(11) = {L, -bf / 2, h / 2, lc};
Point(12) = {L, e, h / 2, lc};
Point(13) = {L, bf / 2, h / 2, lc};
Point(14) = {L, -bf / 2, -h / 2, lc};
Point(15) = {L, e, -h / 2, lc};
Point(16) = {L, bf / 2, -h / 2, lc};
// Root and tip cross-section lines.
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {4, 5};
Line(4) = {5, 6};
Line(5) = {2, 5};
Line(11) = {11, 12};
Line(12) = {12, 13};
Line(13) = {14, 15};
Line(14) = {15, 16};
Line(15) = {12, 15};
// Along the beam.
Line(21) = {1, 11};
Line(22) = {2, 12};
Line(23) = {3, 13};
Line(24) = {4, 14};
Line(25) = {5, 15};
Line(26) = {6, 16};
Curve Loop(1) = {1, 22, -11, -21};
Plane Surface(1) = {1};
Curve Loop(2) = {2, 23, -12, -22};
Plane Surface(2) = {2};
Curve Loop(3) = {3, 25, -13, -24};
Plane Surface(3) = {3};
Curve Loop(4) = {4, 26, -14, -25};
Plane Surface(4) = {4};
Curve Loop(5) = {5, 25, -15, -22};
Plane Surface(5) = {5};
Physical Curve("root") = {1, 2, 3, 4, 5};
Physical Curve("tip_web") = {15};
Physical Curve("junctions") = {22, 25};
Physical Surface("flange_top") = {1, 2};
Physical Surface("flange_bottom") = {3, 4};
Physical Surface("web") = {5};
