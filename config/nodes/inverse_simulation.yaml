# Parameters of the inverse_simulation node (aeroassist_ros.ros.nodes.inverse). Scenario as for
# trajectory_planner; the lockstep timeouts are those of the lockstep client. Times in seconds.
/**/inverse_simulation:
  ros__parameters:
    scenario: case3_nominal
    use_sim_time: true
    recorder_subscribers: 1        # readers each published topic needs before the first step
    profile_timeout_s: 600.0       # wait for guidance/profile (profile laws: the planner solves)
    state_timeout_s: 60.0          # no next state for this long ends the run (0: no limit)
    speculate: true                # compute the next step ahead on the predicted state
    status_period_s: 1.0
    lockstep:
      reply_timeout_s: 5.0
      startup_timeout_s: 60.0      # wait for the dynamics node to match
      publish_timeout_s: 10.0
      real_time_factor: 0.0        # unused by a lockstep client
      service_period_s: 0.1
