# The clamped unit square under a uniform pressure (examples/plate_clamped.yaml) with probes at
# the middle of every edge, on a mesh vertex (the middle points of the edges are vertices of
# meshes/square.geo's meshes) and off one, and at the center: the recovered moments there
# (tests/recovery/check_recovery.py).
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
probe: center,bottom,left,top,right,bottom_off,left_off,top_off,right_off
probe_center: 0.5,0.5,0
probe_bottom: 0.5,0,0
probe_left: 0,0.5,0
probe_top: 0.5,1,0
probe_right: 1,0.5,0
probe_bottom_off: 0.5043,0,0
probe_left_off: 0,0.4961,0
probe_top_off: 0.4972,1,0
probe_right_off: 1,0.5031,0
