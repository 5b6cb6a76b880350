// The structured unit square of meshes/square_structured.geo with alternating diagonals
// (pattern 1: neighbours across the grid lines are mirror images), n = 16 intervals per side,
// for thinshell's in-process meshing (which has no -setnumber). Groups as in square.geo.
n = 16;
pattern = 1;
Include "../../meshes/square_structured.geo";
