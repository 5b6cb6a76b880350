# bad input: a triangle meshed twice (elements 41 and 43 on the same three nodes)
mesh: {file: ../../meshes/duplicate_triangle.msh}
material: {E: 1.092e6, nu: 0.3, thickness: 0.01}
bc: {pinned: plate}
