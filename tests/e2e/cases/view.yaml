# -mesh_view of the unit square: statistics only, no solve.
mesh:
  file: ../../../meshes/square.geo
  size: 0.1
  view: true
