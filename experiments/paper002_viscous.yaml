# Paper 002 (Kalani & Akbarzadeh), viscous friction: the base scenario of
# its Taguchi study with the friction of eq 16, f_e = -m C_e v_e. The values
# below are row 1 of Table 3 (energy/distance 2.7557 J/m in the paper).
#
# Taguchi factor levels (paper 002 Table 1), the L32 design of Table 3:
#   K_n    gait.K_n            {1, 2}
#   l      robot.link_length   {0.08, 0.10, 0.12, 0.14} m
#   m      robot.link_mass     {0.10, 0.12, 0.14, 0.16} kg
#   alpha  gait.alpha          {0.4, 0.5, 0.6, 0.7} rad
# Paper 002's optimum for viscous friction: K_n = 1, l = 0.14, m = 0.1,
# alpha = 0.4 (1.57 J/m, 38 % better than row 1).
#
# Run row 1:   snakesim run experiments/paper002_viscous.yaml
# Full grid (128 cases):
#   snakesim sweep experiments/paper002_viscous.yaml --grid 'gait.K_n=[1,2]' \
#     --grid robot.link_length=0.08:0.14:0.02 --grid robot.link_mass=0.10:0.16:0.02 \
#     --grid gait.alpha=0.4:0.7:0.1 --out out/paper002_viscous_grid
name: paper002_viscous
description: "Paper 002 Taguchi study, viscous friction (eq 16, C_t 1, C_n 5.5), row 1: K_n 1, l 0.08 m, m 0.1 kg, alpha 0.4 rad"

robot:
  links: 16                  # paper 002: 16 links
  link_length: 0.08          # m, factor l, level 1
  link_mass: 0.1             # kg, factor m, level 1
  link_inertia: rod          # not in paper 002: uniform rod, m l^2 / 12
  com_offset: center         # not in paper 002: middle of the link (uniform rod)
  plane: horizontal

environment:
  gravity: 9.81              # does not enter viscous friction (eq 16 has no normal load)
  ground:
    model: viscous           # paper 002 eq 16
    c_t: 1                   # 1/s, paper 002: C_t = 1 (per unit mass, as eq 16 is written)
    c_n: 5.5                 # 1/s, paper 002: C_n = 5.5

gait:
  type: serpenoid            # paper 002 eqs 1-5
  alpha: 0.4                 # rad, factor alpha, level 1
  K_n: 1                     # factor K_n, level 1
  body_length: 0             # L = sum of the links
  # s' is not in paper 002: 0.16 m/s, as in paper002_coulomb.yaml, so the two
  # friction models are compared at the same gait.
  speed: 0.16
  accel: 0
  profile_T: 8

controller:
  # prescribed joint motion (paper 002 eqs 3-5); paper 001's gains (eq 23)
  type: computed_torque
  kp: 20
  kd: 5
  tau_limit: 0

integrator:
  # viscous time constant 1 / C_n = 0.18 s: far from any step limit. Dormand-
  # Prince 5(4) at rtol 1e-3, atol 1e-5 (dt: its first step): every metric
  # within 1e-4 of RK4 at 1.25e-5 s, 50 times cheaper than RK4 at 1e-4 s
  # (docs/convergence.md; --set integrator.method=rk4 runs RK4 at 1e-4 s)
  method: dormand_prince
  dt: 1.0e-4
  rtol: 1.0e-3
  atol: 1.0e-5

initial:
  pose: [0, 0, 0]
  joints: reference
  base_velocity: zero_momentum

run:
  duration: 16               # not in paper 002: two gait periods, as for Coulomb

output:
  rate: 100
