# The optimal 10 deg plane change (optimal_10deg) flown open loop through a world that is not the
# planning model: the plan and the inverse simulation use the nominal vehicle in the US Standard
# Atmosphere 1976, while the 6-DOF flies an atmosphere 15 % denser with a 5 % altitude-correlated
# perturbation, 5 % less lift, and enters the window with its flight-path angle 0.05 deg steeper
# (truth model: aeroassist_ros.core.mission.truth). The exit orbit shows what open-loop guidance
# does with such a world (compare with optimal_10deg).
kind: optimal
description: 'Optimal 10 deg plane change flown open loop through a dispersed world (density +15 %, lift -5 %, entry -0.05 deg)'
vehicle: reference_spacecraft
paper:
  figure: Fig. 5b
  note: not in the paper (dispersed truth model)
planner:
  delta_i_deg: 10.0
inverse:
  step_s: 0.1
  controls:
    thrust_mode: continuous
  window_dynamic_pressure_Pa: 100.0
truth:
  density_scale: 1.15
  density_perturbation:
    sigma: 0.05
    correlation_length_m: 10000.0
    seed: 1
  lift_scale: 0.95
  initial_state_errors:
    flight_path_angle_deg: -0.05
