# Summary of an optimal plane-change plan (the result of PlanPlaneChange; the values of the
# planner's summary.json). SI units unless a name says otherwise.

# Requested and achieved inclination change [rad]
float64 delta_i_target
float64 delta_i_final
# Propellant used over the initial mass m_p / m_i [1], and the all-propulsive reference's
float64 propellant_fraction
float64 propulsive_propellant_fraction
# Mass after the circularization impulse [kg]
float64 final_mass
# Peak heat rate [W/m^2] and wall temperature [K] of the atmospheric pass, and their limits
float64 max_heat_rate
float64 max_wall_temperature
float64 heat_rate_limit
float64 wall_temperature_limit
# Lowest altitude of the pass [m]
float64 min_altitude
# Times on the plan's axis (0 at the deorbit impulse) [s]
float64 interface_entry_time
float64 interface_exit_time
float64 circularization_time
# Final orbit: radius [m], eccentricity [1], inclination [rad] (NaN when not re-integrated)
float64 final_orbit_radius
float64 final_orbit_eccentricity
float64 final_orbit_inclination
# IPOPT: return status (e.g. "Solve_Succeeded"), iterations over every solve, final constraint
# violation (infinity norm, SI of the constraints), and the solver's wall time [s]
string solver_status
uint32 iterations
float64 constraint_violation
float64 solve_time
