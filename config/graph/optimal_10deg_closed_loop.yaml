# ROS parameters of the node graph for scenario optimal_10deg_closed_loop: the optimal 10 deg plane change re-planned during the pass (closed loop)
# Given to every node after config/nodes/<node>.yaml (aeroassist run, launch/aeroassist.launch.py):
#   ros2 launch aeroassist_ros aeroassist.launch.py scenario:=optimal_10deg_closed_loop
# The trajectory_planner node solves the plan first, then re-plans from the states of
# state/vector; the inverse_simulation answers a re-plan step once its plan came.
/**:
  ros__parameters:
    scenario: optimal_10deg_closed_loop
