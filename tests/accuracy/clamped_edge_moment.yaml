# The clamped unit square under a uniform pressure (examples/plate_clamped.yaml) with the
# recovered moment M_yy at the middle of the edge y = 0 as the accuracy quantity: the series of
# tests/solver/plate_series.py gives -0.0513337 q a^2 = -5.13337e-6 (nu = 0.3).
mesh:
  file: ../../meshes/square.geo
  size: 0.015625            # 1/64
material:
  E: 1.092e6
  nu: 0.3
  thickness: 0.01
bc:
  clamped: boundary
load:
  pressure: 1.0e-4
probe: bottom
probe_bottom: 0.5,0,0
reference:
  probe: bottom
  field: moment_nodal
  component: yy
  value: -5.13337e-6
  source: "clamped square, M_yy at the middle of an edge, -0.0513337 q a^2 (series)"
