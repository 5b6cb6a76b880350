// Unit square [0,1] x [0,1] in the plane z = 0, with its center point embedded in the mesh.
// Physical groups: boundary (all four sides), left (x=0), right (x=1), bottom (y=0), top (y=1),
// center (the point (0.5, 0.5)), plate (the surface).
// The characteristic length h can be overridden with thinshell -mesh_size h.
h = 0.05;
Point(1) = {0, 0, 0, h};
Point(2) = {1, 0, 0, h};
Point(3) = {1, 1, 0, h};
Point(4) = {0, 1, 0, h};
Point(5) = {0.5, 0.5, 0, h};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Point{5} In Surface{1};
Physical Curve("bottom") = {1};
Physical Curve("right") = {2};
Physical Curve("top") = {3};
Physical Curve("left") = {4};
Physical Curve("boundary") = {1, 2, 3, 4};
Physical Point("center") = {5};
Physical Surface("plate") = {1};
