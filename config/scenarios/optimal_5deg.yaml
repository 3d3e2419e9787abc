# The optimal aeroassisted plane change of the paper (Fig. 5a): from the circular equatorial
# orbit at 180 km (V_i = 7322 m/s Earth-relative) to the same radius with the plane turned by
# 5 deg, minimum propellant under the heat-rate (50 W/cm^2) and wall-temperature (1666 K)
# limits; then the inverse simulation of its atmospheric pass (outputs alpha_opt, sigma_opt,
# V_opt; J = delta_r^2 + delta_a^2 + beta^2 locally minimum). Planner settings not given here
# take the declared defaults (listed in config/planner/plane_change.yaml).
kind: optimal
description: 'Optimal plane change, Delta i = 5 deg from 180 km, planned then inverse-simulated'
vehicle: reference_spacecraft
paper:
  figure: Fig. 5a
  propellant_fraction: 0.12
  propulsive_fraction: 0.17
  note: thrust 21.8 kN from 1984 to 2131 s; all-propulsive 0.17
planner:
  delta_i_deg: 5.0
inverse:
  step_s: 0.1
  controls:
    thrust_mode: continuous
  window_dynamic_pressure_Pa: 100.0
