# Stability at the thin extreme: t/a = 1e-5 (membrane stiffness 1e10 times the bending
# stiffness), simply supported, uniform pressure giving w = 4e-4 t. Newton must converge with
# the default tolerances and the deflection must match Timoshenko's 0.00406235 q a^4 / D.
#   with E = 1.092e6, nu = 0.3: D = E t^3 / (12 (1 - nu^2)) = 1e-10;
#   w = 4e-9 = 0.00406235 q / D  =>  q = 9.84651741e-17.
mesh: {file: ../../../meshes/square.geo, size: 0.015625}
material: {E: 1.092e6, nu: 0.3, thickness: 1.0e-5}
model: {bending: morley}
bc: {pinned: boundary}
load: {pressure: 9.846517409873599e-17}
probe: center
probe_center: 0.5,0.5,0
reference: {probe: center, component: z, value: 4.0e-9}
