# Slit annular plate under a lifting line force (Sze, Liu & Lo 2004; docs/benchmarks.md section 3):
# inner radius 6, outer radius 10, t = 0.03, E = 21e6, nu = 0; one side of the radial slit
# clamped, the other carrying a vertical line force of up to 0.8 per unit length (total 3.2 on
# the side of length 4). Published converged shell-element values at P/Pmax = 1: w_A = 13.891
# (inner rim), w_B = 17.528 (outer rim); at 0.5: 10.468 and 13.768; at 0.1: 4.277 and 5.876.
# morley: -1.1e-02 on w_B at h = 0.5 (-1.5e-02 at h = 1).
mesh: {file: ../meshes/slit_annulus.geo, size: 0.5}
material: {E: 21.0e6, nu: 0.0, thickness: 0.03}
model: {bending: morley}   # -1.1 % at h = 0.5 (the hinge model -2.9 %, 3 times faster)
bc: {clamped: clamped}
load:
  force: loaded
  force_loaded: [0, 0, 3.2]
  steps: 20
probe: A,B
probe_A: [6, -1.0e-9, 0]     # just on the loaded side of the slit
probe_B: [10, -1.0e-9, 0]
reference: {probe: B, component: z, value: 17.528, source: "Sze, Liu & Lo 2004, w_B at Pmax"}
