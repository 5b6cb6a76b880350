# A unit square plate in uniform biaxial tension, large enough (strains of about 5 % and 2 %) for
# the St. Venant-Kirchhoff membrane's finite-strain measure to matter. Dead total forces of 5
# along x on the right edge and 2 along y on the top edge, spread by length (a uniform traction
# per rest length); x held on the left edge, y on the bottom edge, z on the whole boundary (the
# plate stays flat). Every triangle then has the same homogeneous state, so the membrane force is
# exact: N_xx = 5 / l_y and N_yy = 2 / l_x (force per deformed width), the stretches l_x, l_y
# solving the plane-stress StVK equations (tests/solver/check_tension.py). No moment.
mesh: {file: ../../../meshes/square.geo, size: 0.1}
material: {E: 1.0e4, nu: 0.3, thickness: 0.01}
model: {bending: morley, membrane: stvk}
bc:
  fix_x: left
  fix_y: bottom
  fix_z: boundary
load:
  force: right,top
  force_right: 5,0,0
  force_top: 0,2,0
probe: inside
probe_inside: 0.37,0.61,0
snes: {rtol: 1.0e-13, stol: 1.0e-15}
