# Hinged cylindrical roof under a central point load (Sze, Liu & Lo 2004, section 3.8, table 9a;
# docs/benchmarks.md section 4): snap-through past two limit points, followed by arc-length
# continuation. Quarter model: R = 2540, straight edges 508 long, half-angle 0.1 rad,
# E = 3102.75, nu = 0.3, t = 12.7; straight edges hinged (displacements held, rotation free),
# curved edges free, symmetry planes through the crown line and mid-span; P_max = 3000 on the
# whole roof (750 on the quarter) at the centre. Sze's path (P/Pmax, -W_C): upper limit point
# (0.7421, 11.293), lower limit point (0.1729, 19.852); stiffening branch (0.5093, 25.293),
# (1.0835, 29.374). The run follows the path to P/Pmax = 1.1 (about 40 steps).
mesh: {file: ../meshes/hinged_roof_quarter.geo, size: 8}
material: {E: 3102.75, nu: 0.3, thickness: 12.7}
model: {bending: morley}
bc:
  pinned: hinged
  symmetry_x: crown
  symmetry_y: midspan
load:
  force: center
  force_center: [0, 0, -750]
  control: arclength
  steps: 150
  max_factor: 1.1
arclength: {max: 0.2}       # at most about 20 times the first arc length: a path worth plotting
probe: center
probe_center: [0, 254, 2540]
