// Unit square [0,1] x [0,1] (z = 0) with a strip of width w = 1.5e-5 along the left edge,
// split off by an inner line at x = w. The strip is meshed with nodes on its two long sides
// only, so its triangles are slivers of aspect ratio h / w (about 1e3 at -mesh_size 1/64).
// Physical groups as in square.geo: boundary, left, right, bottom, top, center, plate.
DefineConstant[ w = {1.5e-5, Name "w"} ];
h = 0.05;
Point(1) = {0, 0, 0, h};  Point(2) = {w, 0, 0, h};  Point(3) = {1, 0, 0, h};
Point(4) = {1, 1, 0, h};  Point(5) = {w, 1, 0, h};  Point(6) = {0, 1, 0, h};
Point(7) = {0.5, 0.5, 0, h};
Line(1) = {1, 2}; Line(2) = {2, 3};   // bottom
Line(3) = {3, 4};                     // right
Line(4) = {4, 5}; Line(5) = {5, 6};   // top
Line(6) = {6, 1};                     // left
Line(7) = {2, 5};                     // inner line x = w
Curve Loop(1) = {1, 7, 5, 6};  Plane Surface(1) = {1};   // the sliver strip
Curve Loop(2) = {2, 3, 4, -7}; Plane Surface(2) = {2};
Point{7} In Surface{2};
Physical Curve("bottom") = {1, 2};
Physical Curve("right") = {3};
Physical Curve("top") = {4, 5};
Physical Curve("left") = {6};
Physical Curve("boundary") = {1:6};
Physical Point("center") = {7};
Physical Surface("plate") = {1, 2};
