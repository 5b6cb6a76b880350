# Scordelis-Lo roof (MacNeal & Harder 1985; docs/benchmarks.md section 2), quarter model with two
# symmetry planes. Self-weight 90 per unit area; curved ends on rigid diaphragms (u_x = u_z = 0);
# straight edges free. Reference: vertical displacement at the midpoint of the free edge,
# 0.3006 downward (converged Kirchhoff-Love value). morley: -2.8e-03 at h = 0.5 (the hinge model
# +1.1e-01: thinshell warns hinge_nu_curved and hinge_nu_free_edge). The benchmark is the linear
# answer to a load that deflects the roof by 1.3 t, so thinshell warns linear_large_deflection:
# the nonlinear path (without -model_linear) gives -0.2524, 16 % less.
mesh: {file: ../meshes/scordelis_lo_quarter.geo, size: 0.5}
material: {E: 4.32e8, nu: 0.0, thickness: 0.25}
model: {bending: morley, linear: true}
bc:
  fix_x: diaphragm
  fix_z: diaphragm
  symmetry_y: midspan
  symmetry_x: crown
load: {traction: [0, 0, -90]}
probe: free_mid
probe_free_mid: 16.06969024216,25,19.15111107798
reference: {probe: free_mid, component: z, value: -0.3006,
            source: "Scordelis-Lo, converged Kirchhoff-Love"}
