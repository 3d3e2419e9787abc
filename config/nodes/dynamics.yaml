# Parameters of the dynamics node (aeroassist_ros.ros.nodes.dynamics), which owns sim time and
# runs the lockstep. Scenario as for trajectory_planner. Times in seconds.
/**/dynamics:
  ros__parameters:
    scenario: case3_nominal
    use_sim_time: false            # it publishes /clock
    recorder_subscribers: 1        # readers each published topic needs before the first step
    initial_state_timeout_s: 600.0 # wait for the trimmed state (a first run compiles the engine)
    progress_period_s: 1.0         # wall time between progress lines (0: none); settable
    status_period_s: 1.0
    lockstep:
      reply_timeout_s: 5.0         # no controls for a step within this ends the run; settable
      startup_timeout_s: 60.0      # first step: peers still matching
      publish_timeout_s: 10.0      # a reliable reader (the recorder) must accept a message
      real_time_factor: 0.0        # sim seconds per wall second, 0: as fast as possible; settable
      service_period_s: 0.1        # parameter services served this often between steps
