# Cantilever strip under an end moment (docs/benchmarks.md section 3), to a quarter of the roll-up
# moment: M = (1/4) 2 pi EI / L, EI = E t^3 b / 12 = 100, L = 12, so the end turns by pi/2 and
# the closed form gives w_tip = L (1 - cos phi) / phi = 7.6394, u_tip = -L (1 - sin phi / phi).
# Large rotations with a moment load, load steps, and the energy line search; u_y is free (the
# moment turns the tip about its edge: no sideways drift). The hinge model's effective Poisson
# ratio (-1/3) and the unstructured mesh bias w_tip by +1.5 %; morley +0.009 %.
mesh: {file: ../../../meshes/strip.geo, size: 0.25}
material: {E: 1.2e6, nu: 0, thickness: 0.1}
model: {bending: hinge}   # the tests with morley say -model_bending morley
bc: {clamped: clamp}
load:
  moment: tip
  moment_tip: -13.089969389957471   # m < 0 curls the strip toward +z (right-hand rule, +y edge)
  steps: 16
probe: tip
probe_tip: 12,0.5,0
reference: {probe: tip, component: z, value: 7.6394,
            source: "elastica, w = L (1 - cos phi) / phi, phi = pi/2"}
