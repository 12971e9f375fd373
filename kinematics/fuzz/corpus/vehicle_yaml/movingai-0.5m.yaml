# The benchmark vehicle for Moving AI maps at 1 m/cell: a 0.5 m x 0.5 m footprint (issue 4's goal set).
# Geometry scaled down from the West-Asada prototype; limits are nominal (only the footprint and
# l_t matter for planning).
name: movingai-0.5m
geometry:
  rod_radius: 0.01
  ball_radius: 0.03
  contact_height: 0.045
  sprocket_radius: 0.02
  wheelbase: 0.40
  track_length: 0.40
  footprint: [0.5, 0.5]
limits:
  rod_speed: 50.0
  sprocket_speed: 20.0
  rod_accel: 50.0
  sprocket_accel: 20.0
  slip_speed: 0.3
