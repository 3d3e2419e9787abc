# A small Monte Carlo campaign of the paper's case 1 (level flight at 80 km): the inverse
# simulation holds V, h, beta and sigma while the world's density, lift and drag and the
# engine's thrust direction vary. Short (50 s) so that it is a quick first campaign:
#   aeroassist campaign case1 --runs 20 --out out/campaign_case1
description: "The paper's case 1 for 50 s in dispersed worlds: density, aerodynamic coefficients and thrust misalignment"
scenario: case1
overrides:
  inverse.duration_s: 50.0
dispersions:
  truth.density_scale: {distribution: truncated_normal, mean: 1.0, sigma: 0.08, low: 0.75, high: 1.25, unit: '1'}
  truth.density_perturbation.sigma: {distribution: uniform, low: 0.0, high: 0.05, unit: '1'}
  truth.lift_scale: {distribution: normal, mean: 1.0, sigma: 0.03, unit: '1'}
  truth.drag_scale: {distribution: normal, mean: 1.0, sigma: 0.03, unit: '1'}
  truth.thrust_misalignment.pitch_deg: {distribution: normal, mean: 0.0, sigma: 0.1, unit: deg}
  truth.thrust_misalignment.yaw_deg: {distribution: normal, mean: 0.0, sigma: 0.1, unit: deg}
seeded: [truth.density_perturbation.seed]
success:
  heating_limits: false
timeout_s: 600.0
