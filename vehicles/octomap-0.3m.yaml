# The benchmark vehicle for the OctoMap scans: a 0.3 m x 0.3 m footprint (issue 23).
# Geometry as movingai-0.5m.yaml, scaled down from the West-Asada prototype; limits are nominal (only the footprint and
# l_t matter for planning).
name: octomap-0.3m
geometry:
  rod_radius: 0.01
  ball_radius: 0.03
  contact_height: 0.045
  sprocket_radius: 0.02
  wheelbase: 0.24
  track_length: 0.24
  footprint: [0.3, 0.3]
limits:
  rod_speed: 50.0
  sprocket_speed: 20.0
  rod_accel: 50.0
  sprocket_accel: 20.0
  slip_speed: 0.3
