# An angle-ply [45/-45/-45/45] laminate of the orthotropic ply (D16, D26 nonzero), simply
# supported, uniform pressure. No series is exact here: the reference 4.7532e-6 is the morley
# model's Richardson extrapolation from h = 1/64, 1/128, 1/256 (4.77658e-6, 4.76054e-6,
# 4.75551e-6, observed order 1.68), which a Ritz double-sine series confirms (N = 40, 60, 80
# terms a side: 4.6788, 4.6999, 4.7113, extrapolated 4.756e-6) (tests/sections).
mesh: {file: ../../../meshes/square.geo, size: 0.015625}
material: {E: 1, nu: 0.3, thickness: 0.01, ud: {E1: 25e3, E2: 1e3, G12: 0.5e3, nu12: 0.25}}
section:
  plate: {plies: [ud, ud, ud, ud], ply_thickness: 0.0025, ply_angle: [45, -45, -45, 45]}
model: {linear: true}
bc: {pinned: boundary}
load: {pressure: 1e-6}
probe: center
probe_center: [0.5, 0.5, 0]
reference: {probe: center, component: z, value: 4.7532e-6,
            source: "converged morley extrapolation, confirmed by a Ritz series"}
