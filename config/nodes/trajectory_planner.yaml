# Parameters of the trajectory_planner node (aeroassist_ros.ros.nodes.planner). The scenario is
# chosen with `scenario` (a name in config/scenarios or a YAML path) and `overrides` (KEY=VALUE
# strings, as `aeroassist run --set`); every value of the scenario is also a parameter
# (inverse.step_s ...). Times in seconds.
/**/trajectory_planner:
  ros__parameters:
    scenario: case3_nominal
    use_sim_time: true
    recorder_subscribers: 1        # readers the status topic needs before the first status
    startup_timeout_s: 60.0
    profile_sample_period_s: 1.0   # sampling of the prescribed laws (cases 1-3)
    status_period_s: 1.0
    mode: run                      # run: the graph's; serve: the action plan_plane_change only
    planners_kept: 2               # serve: built planners kept for reuse
