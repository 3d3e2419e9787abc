# ROS parameters of the node graph for scenario optimal_10deg_dispersed: the optimal 10 deg plane change flown open loop through a dispersed world
# Given to every node after config/nodes/<node>.yaml (aeroassist run, launch/aeroassist.launch.py):
#   ros2 launch aeroassist_ros aeroassist.launch.py scenario:=optimal_10deg_dispersed
# The trajectory_planner node solves the plan first; the inverse_simulation and dynamics nodes
# wait for it on guidance/profile (profile_timeout_s, initial_state_timeout_s: 600 s).
/**:
  ros__parameters:
    scenario: optimal_10deg_dispersed
