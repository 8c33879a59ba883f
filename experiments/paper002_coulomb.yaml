# Paper 002 (Kalani & Akbarzadeh, "Effect of friction models on snake robot
# performance"), Coulomb friction: the base scenario of its Taguchi study.
# The values below are row 1 of Table 2 (energy/distance 5.44 J/m in the
# paper); the other rows are reached by overriding the four factors.
#
# Taguchi factor levels (paper 002 Table 1), the L32 design of Table 2:
#   K_n    gait.K_n            {1, 2}
#   l      robot.link_length   {0.08, 0.10, 0.12, 0.14} m
#   m      robot.link_mass     {0.10, 0.12, 0.14, 0.16} kg
#   alpha  gait.alpha          {0.4, 0.5, 0.6, 0.7} rad
# Paper 002's optimum for Coulomb friction: K_n = 1, l = 0.14, m = 0.1,
# alpha = 0.5 (2.58 J/m, 52 % better than row 1).
#
# Run row 1:   snakesim run experiments/paper002_coulomb.yaml
# Full grid (128 cases; the L32 rows are a subset):
#   snakesim sweep experiments/paper002_coulomb.yaml --grid 'gait.K_n=[1,2]' \
#     --grid robot.link_length=0.08:0.14:0.02 --grid robot.link_mass=0.10:0.16:0.02 \
#     --grid gait.alpha=0.4:0.7:0.1 --out out/paper002_coulomb_grid
name: paper002_coulomb
description: "Paper 002 Taguchi study, Coulomb friction (eq 15), row 1: K_n 1, l 0.08 m, m 0.1 kg, alpha 0.4 rad"

robot:
  links: 16                  # paper 002: 16 links
  link_length: 0.08          # m, factor l, level 1
  link_mass: 0.1             # kg, factor m, level 1
  link_inertia: rod          # not in paper 002: uniform rod, m l^2 / 12
  com_offset: center         # not in paper 002: middle of the link (uniform rod)
  plane: horizontal

environment:
  gravity: 9.81
  ground:
    model: coulomb           # paper 002 eq 15
    mu_t: 0.01               # paper 002
    mu_n: 0.55               # paper 002
    # v_c of eq 15 has no value in paper 002: 1 mm/s, under 1 % of the curve
    # speed and resolvable by RK4 at dt = 1e-4 s (v_c / (mu_n g) = 1.9e-4 s).
    v_threshold: 0.001

gait:
  type: serpenoid            # paper 002 eqs 1-5
  alpha: 0.4                 # rad, factor alpha, level 1
  K_n: 1                     # factor K_n, level 1
  body_length: 0             # L = sum of the links (follows robot.link_length in a sweep)
  # s' is not in paper 002: 0.16 m/s, an 8 s gait period at l = 0.08 m
  # (L / (K_n s')); the same s' for every row, so rows differ only in the factors.
  speed: 0.16
  accel: 0
  profile_T: 8

controller:
  # paper 002 prescribes the joint motion (eqs 3-5): computed torque follows it
  # exactly; gains are paper 001's eq 23 values (paper 002 gives none).
  type: computed_torque
  kp: 20
  kd: 5
  tau_limit: 0

integrator:
  # Dormand-Prince 5(4) at rtol 1e-6, atol 1e-8 (dt: its first step): every
  # metric within 1e-4 of RK4 at 1.25e-5 s, 3.9 times cheaper than RK4 at
  # 1e-4 s (docs/convergence.md; --set integrator.method=rk4 runs RK4 at 1e-4 s)
  method: dormand_prince
  dt: 1.0e-4
  rtol: 1.0e-6
  atol: 1.0e-8

initial:
  pose: [0, 0, 0]
  joints: reference
  base_velocity: zero_momentum

run:
  # not in paper 002: 16 s, two gait periods at l = 0.08 m, K_n = 1 (more
  # for larger K_n), long enough for the start-up to weigh little.
  duration: 16

output:
  rate: 100
