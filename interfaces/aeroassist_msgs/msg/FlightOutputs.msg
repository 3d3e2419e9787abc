# Every output of the rigid-body model at t_k with the heating (topic state/flight, published
# by the dynamics node). SI units and radians. Earth: spherical, radius 6371 km; latitude and
# longitude here are geocentric (state/navsat carries WGS-84 geodetic ones).

# stamp: t_k (sim time); frame_id: "earth"
std_msgs/Header header

# Earth-relative speed V [m/s]
float64 speed
# Angle of attack alpha and sideslip beta of the Earth-relative velocity in body axes [rad]
float64 angle_of_attack
float64 sideslip
# Euler angles of the body (FRD) relative to the local North-East-Down frame, 3-2-1 [rad]
float64 roll
float64 pitch
float64 yaw
# Inertial angular velocity, body FRD: p, q, r [rad/s]
float64 roll_rate
float64 pitch_rate
float64 yaw_rate
# Geocentric latitude N, longitude E [rad] and radius R [m]
float64 latitude
float64 longitude
float64 radius
# Mass [kg]
float64 mass
# Flight-path angle gamma, heading psi_v (from East towards North) and bank angle sigma [rad]
float64 flight_path_angle
float64 heading
float64 bank_angle
# Change of the inertial orbit plane's inclination since the start, Delta i [rad]
float64 inclination_change
# Altitude above the spherical Earth, R - 6371 km [m]
float64 altitude
# Angular velocity of the body relative to the Earth, body FRD [rad/s]
float64 relative_roll_rate
float64 relative_pitch_rate
float64 relative_yaw_rate
# Inclination change of the Earth-relative velocity's plane [rad]
float64 inclination_change_relative
# Dynamic pressure [Pa], Mach number [1], Knudsen number Kn = lambda / L [1]
float64 dynamic_pressure
float64 mach
float64 knudsen
# Stagnation heat rate [W/m^2] and radiative-equilibrium wall temperature [K]
float64 heat_rate
float64 wall_temperature
# The vehicle's limits on them (heat_rate <= heat_rate_limit [W/m^2], wall_temperature <=
# wall_temperature_limit [K]), constant over a run, for plots against the limits
float64 heat_rate_limit
float64 wall_temperature_limit
