# Scordelis-Lo roof (docs/benchmarks.md section 2), the full roof without symmetry planes (a check
# of the quarter model's symmetry planes, examples/scordelis_lo.yaml): both curved ends on rigid
# diaphragms (u_x = u_z = 0), straight edges free, self-weight 90 per unit area. Reference:
# vertical displacement at the midpoint of a free edge, 0.3006 downward. morley: -1.1e-02 at
# h = 1 (-2.8e-03 at 0.5, as the quarter model); linear_large_deflection as the quarter model.
mesh: {file: ../meshes/scordelis_lo_full.geo, size: 1}
material: {E: 4.32e8, nu: 0.0, thickness: 0.25}
model: {bending: morley, linear: true}
bc:
  fix_x: diaphragm,diaphragm2
  fix_z: diaphragm,diaphragm2
load: {traction: [0, 0, -90]}
probe: free_mid
probe_free_mid: 16.06969024216,25,19.15111107798
reference: {probe: free_mid, component: z, value: -0.3006,
            source: "Scordelis-Lo, converged Kirchhoff-Love"}
