# Aeroassisted plane change planner (aeroassist_ros/core/planner/problems/plane_change/).
# Every key is declared, with unit, range and meaning, in PlaneChangeConfig; absent keys take
# those defaults. SI units unless the key names another (deg, W/cm^2). Override on the command
# line with `aeroassist plan --delta-i-deg X --set KEY=VALUE` (dotted keys, e.g.
# --set transcription.intervals=20).
delta_i_deg: 10.0                 # target inclination change Delta i_f (the CLI sets it)
orbit_altitude_m: 180000.0        # paper: circular equatorial orbit at 180 km
target_altitude_m: 0.0            # 0: the same radius as the initial orbit
interface_altitude_m: 120000.0    # Kepler coasts above (drag-corrected), point-mass flight below
heat_rate_limit_W_cm2: 0.0        # 0: the vehicle's heating.heat_rate_limit_W_cm2 (50)
wall_temperature_limit_K: 0.0     # 0: the vehicle's heating.wall_temperature_limit_K (1666)
heating_margin: 0.01              # both limits imposed 1 % lower at the collocation points
alpha_min_deg: -10.0
alpha_max_deg: 45.0               # Table 1 spans +-45 deg
bank_min_deg: -180.0
bank_max_deg: 180.0
thrust_max_N: 0.0                 # 0: the vehicle's propulsion.thrust_max_N (89 kN)
impulse_max_m_s: 3000.0           # bound of each impulse component
minimum_altitude_m: 30000.0
phase_duration_min_s: 50.0
phase_duration_max_s: 50000.0
thrust_regularization: 0.0        # w of w * int T^2 / (T_max c m_i) dt (0: none)
coast_refinements: 3              # re-solves that put the drag above 120 km into the coasts
coast_alpha_deg: 0.0              # attitude held on the coasts
coast_tolerance_m_s: 1.0e-4
transcription:                    # the final solve
  method: radau                   # radau (edge controls) or multiple_shooting (linear controls)
  intervals: 15
  degree: 6
  substeps: 4
  control: linear
  symbolic: auto                  # auto: MX (an SX graph of this model builds in seconds)
coarse_start: true                # multi-start on coarse_transcription, then the final mesh
coarse_transcription:
  method: radau
  intervals: 8
  degree: 5
  substeps: 4
  control: linear
  symbolic: auto
coarse_max_iterations: 150
ipopt:
  tolerance: 1.0e-8
  constraint_tolerance: 1.0e-8
  acceptable_tolerance: 1.0e-6
  accept_acceptable: true
  max_iterations: 500
  max_wall_time_s: 600.0
  print_level: 0
  linear_solver: mumps
  mu_strategy: adaptive
  mu_init: 0.1
  hessian: exact
  nlp_scaling_method: gradient-based
guess:                            # the documented starting guess (plane_change_guess)
  perigee_altitude_m: 78000.0     # Hohmann-like deorbit to this vacuum perigee
  glide_offset_m: 1000.0          # glide this far above the heat-limited altitude
  glide_thrust: sustain           # variant 0; the multi-start also tries 'none'
  altitude_time_constant_s: 150.0
  flight_path_time_constant_s: 40.0
  max_glide_orbits: 0.3
  apoapsis_overshoot_m: 5000.0
  samples: 301
  starts: 2                       # multi-start: the first N of GUESS_VARIANTS
