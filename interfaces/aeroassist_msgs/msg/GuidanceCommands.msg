# What the inverse simulation commanded at t_k (topic guidance/commands): the c.g.-level
# pseudo-controls, the imposed laws, the Newton figures and the limits hit. SI units, radians.

# stamp: t_k (sim time); frame_id: "base_link"
std_msgs/Header header

# Commanded angle of attack, sideslip and bank angle [rad]
float64 angle_of_attack
float64 sideslip
float64 bank_angle
# Commanded thrust [N]
float64 thrust
# Commanded inertial body rates, body FRD [rad/s]
float64 roll_rate
float64 pitch_rate
float64 yaw_rate
# The imposed output laws at t_k: desired_names[i] (an output of FlightOutputs, e.g. "speed",
# "altitude", "inclination_change", or "roll_rate_law") has the desired value desired[i] (SI)
string[] desired_names
float64[] desired
# Cost J of the step (redundant problems; 0 otherwise) [1], Newton iterations of the step, and
# the largest residual of the c.g.-level conditions at the solution (SI of each condition)
float64 cost
uint32 newton_iterations
float64 residual
# Limits hit in this step
bool saturated_thrust_min
bool saturated_thrust_max
bool saturated_propellant
bool saturated_elevator
bool saturated_aileron
bool saturated_rudder
