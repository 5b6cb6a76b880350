// A .geo with a syntax error on line 3 (the unit tests expect gmsh to say so).
Point(1) = {0, 0, 0, 0.1};
Line(1) = {1, 2;
