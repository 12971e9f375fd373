# A factory-scale ball-track vehicle that carries a payload between manufacturing stations.
# Scaled up from the West & Asada layout; all values are design assumptions, not measurements.
name: factory-agv
geometry:
  rod_radius: 0.025        # r: 50 mm rods carry a loaded vehicle
  ball_radius: 0.060       # R: 120 mm polyurethane balls
  contact_height: 0.085    # h_r > R: rods touch above the ball centres
  sprocket_radius: 0.040   # r_s
  wheelbase: 0.900         # l_w: track centrelines
  track_length: 0.700      # l_t: ball contact length; shorter means less slip per radian (eq. 27)
  footprint: [1.200, 0.800]  # length along body x, width along body y: a euro-pallet-sized deck
limits:
  rod_speed: 48.0          # rad/s: 1.2 m/s along body x
  sprocket_speed: 8.0      # rad/s: k = 0.136 m/rad, ~1.09 m/s along body y
  rod_accel: 20.0          # rad/s^2: 0.5 m/s^2 with a payload
  sprocket_accel: 3.5      # rad/s^2: ~0.48 m/s^2
  slip_speed: 0.25         # m/s at the track ends: omega <= 0.71 rad/s
  rod_jerk: 100.0          # rad/s^3
  sprocket_jerk: 18.0      # rad/s^3
motor:
  back_emf_constant: 0.06     # V s/rad
  armature_resistance: 0.35   # ohm
  gear_ratio: 12.0
  supply_voltage: 48.0        # V
  current_limit: 25.0         # A
  gear_efficiency: 0.85
inertia:
  mass: 180.0              # kg including a 100 kg payload
  yaw_inertia: 30.0        # kg m^2
encoders:
  counts_per_rev: 4096
