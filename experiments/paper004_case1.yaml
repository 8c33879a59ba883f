# Paper 004 ("Analysis of creeping locomotion of a snake-like robot"),
# simulation one, case one: shape to motion on a slippery surface. The joints
# follow the serpenoid (eq 8) while s(t) follows the trapezoidal profile of
# sec. 4; the simulator derives the base motion and the joint torques
# (eq 11), which is what computed torque does with the state on the reference.
#
# Run it:  snakesim run experiments/paper004_case1.yaml
name: paper004_case1
description: "Paper 004 simulation one, case one: mu_t 0.001, mu_n 0.5, static/dynamic Coulomb (eq 4), alpha_0 60 deg, K_n 1"

robot:
  links: 20                  # paper 004: 20 links (joints 1..19)
  # Paper 004's Table I (link length and mass) is lost in the text. Chosen:
  # l = 0.1 m and m = 1 kg per link. With 1 kg links the static forces of
  # sec. 4 (5 N here, 4 N in case two) are 0.51 and 0.41 of the link weight,
  # ordinary static friction coefficients, and exceed the dynamic friction in
  # both cases, as static friction must; with 0.1 kg links they would be five
  # times the weight. l = 0.1 m is a common module length for such robots.
  link_length: 0.1
  link_mass: 1.0
  link_inertia: rod          # not in paper 004: uniform rod, m l^2 / 12
  com_offset: center         # paper 004 has l_ci without a value: the middle of the link
  plane: horizontal

environment:
  gravity: 9.81
  ground:
    model: coulomb_static    # paper 004 eq 4
    mu_t: 0.001              # paper 004 case one
    mu_n: 0.5                # paper 004 case one
    f_static_t: 5            # N, paper 004 case one
    l_t: 1.0e-5              # m, paper 004 case one
    f_static_n: 0            # N, paper 004 case one
    l_n: 0                   # m, paper 004 case one (pure dynamic friction normal to the link)
    # Paper 004 gives no damping for the sticking phase: none.
    damping_t: 0
    damping_n: 0
    # Regularisation of sign(v) while sliding (paper 004 uses sign(v) as is):
    # 1 mm/s, small against the body speed (up to 0.8 m/s) and resolvable by
    # RK4 at dt = 1e-4 s (v / (mu_n g) = 2e-4 s).
    v_threshold: 0.001

gait:
  type: serpenoid            # paper 004 eqs 7-8
  alpha: 1.0471975511965976  # rad, alpha_0 = 60 deg (paper 004)
  K_n: 1                     # paper 004 simulation one
  body_length: 0             # L = sum of the links (paper 004: L = sum of l_i)
  speed: 0                   # unused: s' follows the acceleration profile below
  accel: 1                   # m/s^2, paper 004: a = 1
  profile_T: 8               # s, paper 004: T = 8 (s'' = a, 0, -a over T/10, 8T/10, T/10)

controller:
  # shape to motion (paper 004 eq 11): the joints are prescribed; computed
  # torque realises them. Paper 004 has no gains (its joints are exact):
  # paper 001's eq 23 values, which only correct round-off here.
  type: computed_torque
  kp: 20
  kd: 5
  tau_limit: 0

integrator:
  # 1e-4 s resolves the sticking phase: its stiffness f_s / l_t = 5e5 N/m on
  # a 1 kg link oscillates at 707 rad/s (0.07 rad per step).
  # Dormand-Prince 5(4) at rtol 1e-7, atol 1e-9 (dt: its first step) keeps
  # every metric within 1e-4 of RK4 at 1.25e-5 s, about 5 times cheaper than
  # RK4 at 1e-4 s, which is 2e-3 (case 1) and 2e-4 (case 2) off it
  # (docs/convergence.md; --set integrator.method=rk4 runs RK4 at 1e-4 s)
  method: dormand_prince
  dt: 1.0e-4
  rtol: 1.0e-7
  atol: 1.0e-9

initial:
  pose: [0, 0, 0]
  joints: reference          # on the serpenoid at s = 0
  base_velocity: zero_momentum   # at rest: s'(0) = 0

run:
  duration: 8                # paper 004: T = 8 s

output:
  rate: 100
