# A tube under internal pressure between two parallel symmetry planes (the pinched cylinder's
# octant: R = 300, from y = 0 to y = 300, t = 3, E = 3e6, nu = 0.3), held only by its symmetry
# planes. Both ends hold u_y (plane strain), so the hoop strain gives the membrane closed form
# w = (1 - nu^2) p R^2 / (E t) = 0.0091, uniform along the tube. Two parallel planes cannot both
# hold the volume's origin: the pressure is a follower load here (the potential from an origin
# on one plane had the crown at -0.0377).
mesh: {file: ../../../meshes/pinched_cylinder_octant.geo, size: 10}
material: {E: 3.0e6, nu: 0.3, thickness: 3}
bc:
  symmetry_y: mid,diaphragm
  symmetry_x: top
  symmetry_z: side
load: {pressure: 1}
probe: crown,side_end
probe_crown: [0, 0, 300]
probe_side_end: [300, 300, 0]
reference: {probe: crown, component: z, value: 0.0091,
            source: "membrane closed form (1 - nu^2) p R^2 / (E t)"}
