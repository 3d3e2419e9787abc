# The optimal aeroassisted plane change of the paper (Fig. 5b): from the circular equatorial
# orbit at 180 km (V_i = 7322 m/s Earth-relative) to the same radius with the plane turned by
# 10 deg, minimum propellant under the heat-rate (50 W/cm^2) and wall-temperature (1666 K)
# limits; then the inverse simulation of its atmospheric pass (outputs alpha_opt, sigma_opt,
# V_opt; J = delta_r^2 + delta_a^2 + beta^2 locally minimum). Planner settings not given here
# take the declared defaults (listed in config/planner/plane_change.yaml).
kind: optimal
description: 'Optimal plane change, Delta i = 10 deg from 180 km, planned then inverse-simulated'
vehicle: reference_spacecraft
paper:
  figure: Fig. 5b
  propellant_fraction: 0.22
  propulsive_fraction: 0.30
  note: thrust 58 kN from 1853 to 1968 s; all-propulsive 0.30
planner:
  delta_i_deg: 10.0
inverse:
  step_s: 0.1
  controls:
    thrust_mode: continuous
  window_dynamic_pressure_Pa: 100.0
