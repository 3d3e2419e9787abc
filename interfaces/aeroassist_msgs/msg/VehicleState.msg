# Rigid-body state of the vehicle at t_k: the lockstep request (topic state/vector, published by
# the dynamics node, answered by the inverse simulation) and the trimmed initial state (topic
# initial_state). SI units, float64, lossless (the graph is bit-identical to the core).
# Frames: E = Earth-centred, Earth-fixed (ECEF, frame id "earth", REP-105); B = body axes FRD
# (forward, right, down) at the centre of mass, the core's body axes. /tf carries the same
# attitude as earth -> base_link with base_link = body FLU (REP-103).

# stamp: t_k = k dt (sim time, whole nanoseconds); frame_id: "earth"
std_msgs/Header header

# Position of the centre of mass B relative to the Earth's centre, ECEF components [m]
float64 r_be_e_x
float64 r_be_e_y
float64 r_be_e_z
# Earth-relative velocity of B, ECEF components [m/s]
float64 v_be_e_x
float64 v_be_e_y
float64 v_be_e_z
# Attitude quaternion from ECEF to body FRD, scalar first (q0 = cos(angle/2)) [1]
float64 q_be_0
float64 q_be_1
float64 q_be_2
float64 q_be_3
# Inertial angular velocity of the body, body FRD components: roll rate p, pitch rate q,
# yaw rate r [rad/s]
float64 omega_bi_b_x
float64 omega_bi_b_y
float64 omega_bi_b_z
# Mass [kg]
float64 mass
# Impulse of the on-off pulse train beyond the mean thrust so far [N s] (0 with continuous thrust)
float64 impulse_excess
# Step index k (t_k = k dt)
uint64 step
