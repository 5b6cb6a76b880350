# A laminated plate: a 1 x 1 simply supported square of a carbon-epoxy cross-ply [0/90/90/0]
# (plies 1 mm each, E1 = 140 GPa, E2 = 10 GPa, G12 = 5 GPa, nu12 = 0.3, with strengths for the
# failure index) under a pressure of 20 Pa, small enough (a deflection of t/12) for the linear
# model; the deflection as the Navier double series gives it (tests/sections has the checks).
# Units: m, Pa.
mesh: {file: ../meshes/square.geo, size: 0.015625}
material:
  cfrp:
    {E1: 140e9, E2: 10e9, G12: 5e9, nu12: 0.3, Xt: 1500e6, Xc: 1200e6, Yt: 50e6, Yc: 250e6, S: 70e6,
     f12: -0.5}
section:
  plate: {plies: [cfrp, cfrp, cfrp, cfrp], ply_thickness: 1.0e-3, ply_angle: [0, 90, 90, 0],
          orientation: [1, 0, 0]}
model: {linear: true}
bc: {pinned: boundary}
load: {pressure: 20}
probe: center
probe_center: [0.5, 0.5, 0]
reference:
  probe: center
  component: z
  value: 3.4334675e-4
  source: "Navier double series, D11 = 664.27, D22 = 140.91, D12 + 2 D66 = 69.44 (lamination theory)"
