# bad input: quadrilaterals only
mesh: {file: ../../meshes/quads.msh}
material: {E: 1.092e6, nu: 0.3, thickness: 0.01}
bc: {clamped: boundary}
load: {pressure: 1.0e-4}
probe: center
probe_center: 0.5,0.5,0
