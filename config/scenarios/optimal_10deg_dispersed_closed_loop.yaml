# The optimal 10 deg plane change flown closed loop (optimal_10deg_closed_loop) through the
# dispersed world of optimal_10deg_dispersed: density 15 % above the planning model with a 5 %
# altitude-correlated perturbation, 5 % less lift, the window entered 0.05 deg steeper. The
# planner re-plans from the measured 6-DOF state with its own (nominal) model, its density and
# lift scaled by those it measures on the 6-DOF (guidance.density_estimate and lift_estimate,
# on by default; --set guidance.density_estimate=false --set guidance.lift_estimate=false
# re-plans with the model as it is): it sees the world only through the state.
kind: optimal
description: 'Optimal 10 deg plane change re-planned during the pass through a dispersed world (density +15 %, lift -5 %, entry -0.05 deg)'
vehicle: reference_spacecraft
paper:
  figure: Fig. 5b
  note: not in the paper (dispersed truth model, closed-loop guidance)
planner:
  delta_i_deg: 10.0
inverse:
  step_s: 0.1
  controls:
    thrust_mode: continuous
  window_dynamic_pressure_Pa: 100.0
guidance:
  replan_period_s: 100.0
  replan_min_remaining_s: 200.0
truth:
  density_scale: 1.15
  density_perturbation:
    sigma: 0.05
    correlation_length_m: 10000.0
    seed: 1
  lift_scale: 0.95
  initial_state_errors:
    flight_path_angle_deg: -0.05
