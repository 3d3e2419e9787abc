# The reference spacecraft with the first calibration of the Knudsen number (DESIGN.md 4.4,
# first choice): Kn = lambda / l_ref with l_ref = 6.3 cm, so that Kn(80 km) = 0.07 as Table 1's
# header reads. The flow is then far more rarefied through the pass than with the paper's
# Kn = lambda / L of reference_spacecraft.yaml ((L/D)max 1.88 at 75 km, 0.60 at 90 km); kept
# for sensitivity studies (aeroassist sensitivity, --vehicle reference_spacecraft_rarefied).
# SI units unless the key names another (deg, W/cm^2). Every key is declared, with its unit,
# range and meaning, in aeroassist_ros/core/models/vehicle_config.py; absent keys take those defaults.
name: reference_spacecraft_rarefied
description: Reference spacecraft, Kn calibrated to 0.07 at 80 km (l_ref = 6.3 cm)

mass:
  mass_kg: 8562.0             # Fig. 1, initial mass m_i
  dry_mass_kg: 3000.0
  inertia_xx_kg_m2: 10185.0   # Fig. 1
  inertia_yy_kg_m2: 45547.0
  inertia_zz_kg_m2: 48326.0

propulsion:
  specific_impulse_s: 400.0   # paper, "Spacecraft"
  thrust_max_N: 89000.0       # T0 of case 1
  pulse_thrust_N: 89000.0
  pulse_width_s: 0.02          # short pulses: 89 kN x 0.02 s = 0.21 m/s per pulse
  max_pulse_frequency_Hz: 50.0  # 1 / pulse width: up to a continuous burn

aerodynamics:
  model: transition           # transition (Table 1 corrected for M, Kn) or table (Table 1 everywhere)
  reference_area_m2: 26.62    # Fig. 1
  overall_length_m: 8.62      # Fig. 1
  span_m: 4.23                # Fig. 1
  moment_reference_length_m: 8.62
  # lambda(80 km, US76) / 0.07: Kn = 0.07 at 80 km (the first reading of DESIGN.md 4.4)
  knudsen_reference_length_m: 0.06289
  ratio_of_specific_heats: 1.4
  wall_temperature_K: 1000.0
  normal_momentum_accommodation: 1.0      # fully diffuse re-emission
  tangential_momentum_accommodation: 1.0
  energy_accommodation: 1.0
  internal_energy_accommodation: 1.0
  continuum_skin_friction: 0.0
  table_file: table1_m21_kn007.csv
  # The printed "C_mx x 10" header read literally gives dC_mx/dbeta = -3.3 /rad at 25 deg
  # (lateral centre of pressure twice the span out): read as x 10^3 instead (README).
  table_rolling_moment_factor: 0.01
  table_mach: 21.0
  table_knudsen: 0.07
  table_freestream_temperature_K: 198.64  # US76 at 80 km
  extension_blend_deg: 5.0

geometry:                     # stand-in panel geometry, see core/models/aero/panels.py
  nose_height_m: 0.35
  base_height_m: 1.6
  cg_from_nose_m: 5.45
  cg_above_bottom_m: 0.4
  fin_area_m2: 2.0

control_surfaces:             # paper: "about 8% of the reference lifting surface"
  elevator:
    area_fraction: 0.08
    chord_m: 1.05
    min_deflection_deg: -30.0
    max_deflection_deg: 30.0
    max_rate_deg_s: 20.0
  aileron:                    # the pair; each aileron has half of this area
    area_fraction: 0.08
    chord_m: 1.05
    min_deflection_deg: -30.0
    max_deflection_deg: 30.0
    max_rate_deg_s: 20.0
  rudder:
    area_fraction: 0.08
    chord_m: 1.05
    min_deflection_deg: -30.0
    max_deflection_deg: 30.0
    max_rate_deg_s: 20.0

heating:
  nose_radius_m: 1.0
  sutton_graves_constant: 1.7415e-4
  emissivity: 0.85
  heat_rate_limit_W_cm2: 50.0     # paper
  wall_temperature_limit_K: 1666.0
