// Unit square [0,1] x [0,1] in the plane z = 0, structured: four Transfinite quadrants meeting
// at the center (0.5, 0.5), each split into right triangles. n (even) intervals per side.
// -mesh_size does not change a Transfinite mesh: override n instead, e.g.
//   gmsh -2 square_structured.geo -setnumber n 64 -o sq64.msh   (tools/study.py --geo-number)
// pattern: 0 = "Left" diagonals everywhere (one direction), 1 = "Alternate" (crossed pairs),
//          2 = quadrants mirrored about the center lines (a "union jack" at the coarse level).
// Physical groups as in square.geo: boundary, left, right, bottom, top, center, plate.
DefineConstant[ n = {16, Name "n"}, pattern = {0, Name "pattern"} ];
m = Round(n / 2) + 1;
Point(1) = {0, 0, 0};   Point(2) = {0.5, 0, 0};   Point(3) = {1, 0, 0};
Point(4) = {0, 0.5, 0}; Point(5) = {0.5, 0.5, 0}; Point(6) = {1, 0.5, 0};
Point(7) = {0, 1, 0};   Point(8) = {0.5, 1, 0};   Point(9) = {1, 1, 0};
Line(1) = {1, 2}; Line(2) = {2, 3};            // bottom
Line(3) = {3, 6}; Line(4) = {6, 9};            // right
Line(5) = {9, 8}; Line(6) = {8, 7};            // top
Line(7) = {7, 4}; Line(8) = {4, 1};            // left
Line(9) = {2, 5}; Line(10) = {5, 8};           // x = 0.5
Line(11) = {4, 5}; Line(12) = {5, 6};          // y = 0.5
Curve Loop(1) = {1, 9, -11, 8};   Plane Surface(1) = {1};
Curve Loop(2) = {2, 3, -12, -9};  Plane Surface(2) = {2};
Curve Loop(3) = {12, 4, 5, -10};  Plane Surface(3) = {3};
Curve Loop(4) = {11, 10, 6, 7};   Plane Surface(4) = {4};
Transfinite Curve{1:12} = m;
If (pattern == 0)
  Transfinite Surface{1} = {1, 2, 5, 4} Left;
  Transfinite Surface{2} = {2, 3, 6, 5} Left;
  Transfinite Surface{3} = {5, 6, 9, 8} Left;
  Transfinite Surface{4} = {4, 5, 8, 7} Left;
ElseIf (pattern == 1)
  Transfinite Surface{1:4} Alternate;
Else
  Transfinite Surface{1} = {1, 2, 5, 4} Left;
  Transfinite Surface{2} = {2, 3, 6, 5} Right;
  Transfinite Surface{3} = {5, 6, 9, 8} Left;
  Transfinite Surface{4} = {4, 5, 8, 7} Right;
EndIf
Physical Curve("bottom") = {1, 2};
Physical Curve("right") = {3, 4};
Physical Curve("top") = {5, 6};
Physical Curve("left") = {7, 8};
Physical Curve("boundary") = {1:8};
Physical Point("center") = {5};
Physical Surface("plate") = {1:4};
