# Monte Carlo campaign of the optimal 10 deg plane change (scenario optimal_10deg): the plan and
# the inverse simulation use the nominal model; every run flies a world drawn from the
# dispersions below (scenario key `truth`), and re-plans the circularization from its measured
# exit state. Values are 1-sigma unless bounded. Run with
#   aeroassist campaign optimal_10deg --runs 200 --seed 1 --out out/campaign
description: 'Optimal 10 deg plane change in dispersed worlds: density, perturbation, C_L, C_D, Isp, thrust misalignment, mass and entry errors'
scenario: optimal_10deg
dispersions:
  truth.density_scale: {distribution: truncated_normal, mean: 1.0, sigma: 0.08, low: 0.75, high: 1.25, unit: '1'}
  truth.density_perturbation.sigma: {distribution: uniform, low: 0.0, high: 0.05, unit: '1'}
  truth.lift_scale: {distribution: normal, mean: 1.0, sigma: 0.03, unit: '1'}
  truth.drag_scale: {distribution: normal, mean: 1.0, sigma: 0.03, unit: '1'}
  truth.specific_impulse_scale: {distribution: normal, mean: 1.0, sigma: 0.01, unit: '1'}
  truth.mass_error_kg: {distribution: normal, mean: 0.0, sigma: 20.0, unit: kg}
  truth.initial_state_errors.flight_path_angle_deg: {distribution: normal, mean: 0.0, sigma: 0.02, unit: deg}
  truth.initial_state_errors.speed_m_s: {distribution: normal, mean: 0.0, sigma: 1.0, unit: m/s}
  truth.initial_state_errors.heading_deg: {distribution: normal, mean: 0.0, sigma: 0.01, unit: deg}
  truth.thrust_misalignment.pitch_deg: {distribution: normal, mean: 0.0, sigma: 0.1, unit: deg}
  truth.thrust_misalignment.yaw_deg: {distribution: normal, mean: 0.0, sigma: 0.1, unit: deg}
seeded: [truth.density_perturbation.seed]
success:
  radius_tolerance_m: 1000.0
  eccentricity_tolerance: 0.001
  inclination_tolerance_deg: 0.01
  heating_limits: true
timeout_s: 1800.0
