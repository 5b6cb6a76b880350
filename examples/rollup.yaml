# Cantilever strip rolled up by an end moment into a full circle (Sze, Liu & Lo 2004;
# docs/benchmarks.md section 3): L = 12, b = 1, t = 0.1, E = 1.2e6, nu = 0, EI = 100; clamped at
# x = 0, end moment up to Mmax = 2 pi EI / L = 52.36 on the tip edge. Closed form with
# phi = M L / EI: -u_tip = L (1 - sin(phi)/phi), w_tip = L (1 - cos(phi)) / phi; at Mmax the tip
# returns to the clamp (u_tip = -12, w_tip = 0). morley: +9.2e-05 on u_tip at h = 0.25.
# The benchmark is plane bending. u_y is held on the whole strip. Without it (now that the end
# moment turns the tip about its edge, with no spurious torque about the strip's axis) the
# hinge model reaches Mmax with the tip 2.5 % of L from the clamp and |u_y| < 0.12; the morley
# model stays in plane to 0.8 Mmax (|u_y| < 0.03) but its nearly closed ring then drifts
# sideways (u_y 0.5 at 0.915 Mmax) and Newton fails there.
mesh: {file: ../meshes/strip.geo, size: 0.25}
material: {E: 1.2e6, nu: 0.0, thickness: 0.1}
model: {bending: morley}
bc:
  clamped: clamp
  fix_y: strip
load:
  moment: tip
  moment_tip: -52.35987755982988   # m < 0 curls the strip toward +z
  steps: 32
probe: tip
probe_tip: [12, 0.5, 0]
reference: {probe: tip, component: x, value: -12.0,
            source: "closed form at Mmax: the tip back at the clamp"}
