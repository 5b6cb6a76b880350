# Model advice: a clamped cylindrical patch (meshes/cylinder_patch.geo: R = 1, span 1) under a
# small pressure. t = 0.05: span^2/(R t) = 20 (a curved shell), sqrt(R t) = 0.22 against
# boundary edges of 0.08 (the bending boundary layer resolved), t/R = 0.05 (thin). Clean with
# morley; -model_bending hinge, a coarser mesh or a thicker shell each bring one warning.
mesh: {file: ../../../meshes/cylinder_patch.geo, size: 0.08}
material: {E: 1.0e4, nu: 0.3, thickness: 0.05}
model: {bending: morley, linear: true}
bc: {clamped: [arc0, arc1, side0, side1]}
load: {pressure: 1.0e-4}
