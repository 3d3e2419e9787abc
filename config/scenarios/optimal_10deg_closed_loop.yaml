# The optimal 10 deg plane change (optimal_10deg) flown closed loop: during the atmospheric pass
# the planner re-plans the rest of the pass, the exit, the coast and the circularization from the
# measured 6-DOF state every guidance.replan_period_s of sim time (receding horizon, warm-started
# from the plan flown; aeroassist_ros.core.mission.closed_loop), and the inverse simulation flies
# each re-plan from the step it was made at. The world is the planning model (compare with
# optimal_10deg, open loop, and optimal_10deg_dispersed_closed_loop).
kind: optimal
description: 'Optimal 10 deg plane change, re-planned during the pass from the measured state (closed loop)'
vehicle: reference_spacecraft
paper:
  figure: Fig. 5b
  note: not in the paper (closed-loop guidance)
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
