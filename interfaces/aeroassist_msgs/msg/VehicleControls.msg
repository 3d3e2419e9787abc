# Surface and thrust commands: the lockstep reply (topic controls, published by the inverse
# simulation), stamped like the state it answers (t_k) and held over [t_k, t_k+1).
# SI units and radians; deflections follow the core's sign conventions (body FRD).

# Values of thrust_mode
uint8 THRUST_CONTINUOUS = 0
uint8 THRUST_PULSES = 1

# stamp: t_k of the state answered; frame_id: "base_link"
std_msgs/Header header
# THRUST_CONTINUOUS: throttle is used and pulse_frequency is 0;
# THRUST_PULSES: on-off pulses of full thrust at pulse_frequency, throttle is 0
uint8 thrust_mode

# Thrust along body x, mean over the step [N]
float64 thrust
# Elevator deflection delta_e [rad]
float64 elevator
# Aileron deflection delta_a [rad]
float64 aileron
# Rudder deflection delta_r [rad]
float64 rudder
# Throttle delta_T = thrust / maximum thrust [1] (THRUST_CONTINUOUS)
float64 throttle
# Burning frequency nu_T of the pulses [Hz] (THRUST_PULSES)
float64 pulse_frequency
