// A "V": two unit square flaps joined along the fold line x = z = 0 (0 <= y <= 1), mirror images
// of each other in the plane z = 0, opening angle 2 a (a = 0.5 deg by default: the plate is
// folded by 179 deg, so the fold hinges' rest dihedral angle is 179 deg). Both flaps are
// Transfinite with the same corner order, so the mesh is exactly mirror-symmetric in z.
// Physical groups: fold (the fold line), endA, endB (the far edges), flapA (z > 0), flapB.
DefineConstant[ a = {0.5, Name "a"}, n = {16, Name "n"} ];
c = Cos(a * Pi / 180); s = Sin(a * Pi / 180);
Point(1) = {0, 0, 0};      Point(2) = {0, 1, 0};
Point(3) = {c, 0, s};      Point(4) = {c, 1, s};
Point(5) = {c, 0, -s};     Point(6) = {c, 1, -s};
Line(1) = {1, 2};                          // fold
Line(2) = {1, 3}; Line(3) = {3, 4}; Line(4) = {2, 4};     // flap A
Line(5) = {1, 5}; Line(6) = {5, 6}; Line(7) = {2, 6};     // flap B
Curve Loop(1) = {2, 3, -4, -1}; Surface(1) = {1};
Curve Loop(2) = {5, 6, -7, -1}; Surface(2) = {2};
Transfinite Curve{1:7} = n + 1;
Transfinite Surface{1} = {1, 3, 4, 2} Left;
Transfinite Surface{2} = {1, 5, 6, 2} Left;
Physical Curve("fold") = {1};
Physical Curve("endA") = {3};
Physical Curve("endB") = {6};
Physical Surface("flapA") = {1};
Physical Surface("flapB") = {2};
