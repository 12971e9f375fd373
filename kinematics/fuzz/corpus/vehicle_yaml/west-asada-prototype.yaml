# The West & Asada prototype (ICRA 1992, section 4.1): 8.5 in x 8.5 in, aluminium, two tracks of
# rubber balls between rubber-coated steel rods, four brushed PM DC motors.
# The paper gives only the overall size. Every other number below is an ASSUMPTION, chosen to be
# consistent with that size and with parts of the period; each says why.
name: west-asada-prototype
geometry:
  rod_radius: 0.005        # r: 10 mm rods, a common ground-steel size that fits inside a 216 mm chassis
  ball_radius: 0.0127      # R: 1 in rubber balls (the track height is then ~30 mm)
  contact_height: 0.0190   # h_r: rods touch the balls above their centres (h_r > R is required); 19 mm
  sprocket_radius: 0.010   # r_s: a small roller-chain sprocket, 20 mm pitch diameter
  wheelbase: 0.150         # l_w: track centrelines 150 mm apart, tracks ~50 mm wide inside 216 mm
  track_length: 0.160      # l_t: balls touch over 160 mm of the 216 mm length
  footprint: [0.2159, 0.2159]  # 8.5 in x 8.5 in, as the paper states
limits:
  rod_speed: 40.0          # rad/s at the rod: 0.2 m/s along body x with r = 5 mm
  sprocket_speed: 12.0     # rad/s at the sprocket: ~0.36 m/s along body y with k = r_s h_r/(h_r - R)
  rod_accel: 80.0          # rad/s^2: 0.4 m/s^2, well under the friction limit of rubber on a floor
  sprocket_accel: 25.0     # rad/s^2: ~0.75 m/s^2 along body y
  slip_speed: 0.05         # m/s at the track ends: keeps rotation gentle (omega <= 0.625 rad/s)
motor:                     # small brushed PM motors behind a gearbox (typical 12 V hobby-robot parts)
  back_emf_constant: 0.0095   # V s/rad at the motor shaft
  armature_resistance: 2.5    # ohm
  gear_ratio: 30.0            # motor revolutions per rod/sprocket revolution
  supply_voltage: 12.0        # V
  current_limit: 2.0          # A
  gear_efficiency: 0.7
inertia:
  mass: 3.0                # kg: aluminium chassis, four motors, batteries
  yaw_inertia: 0.025       # kg m^2: ~ m (a^2 + b^2) / 12 for a 0.216 m square, plus margin
encoders:
  counts_per_rev: 2000     # counts per rod/sprocket revolution (a 500-line quadrature encoder behind 1:1)
