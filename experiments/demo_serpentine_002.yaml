# The default demo: paper 002's 16-link serpentine snake on flat ground with
# anisotropic Coulomb friction, at the factor levels of row 1 of its Taguchi
# L32 design (Table 2: K_n = 1, l = 0.08 m, m = 0.1 kg, alpha = 0.4 rad;
# energy/distance 5.44 J/m in the paper).
#
# Run it:  snakesim run experiments/demo_serpentine_002.yaml
name: demo_serpentine_002
description: "Paper 002, 16-link serpentine snake, Coulomb friction (mu_t 0.01, mu_n 0.55), Taguchi row 1"

robot:
  links: 16                  # paper 002: a 16-link snake
  link_length: 0.08          # m, paper 002 Table 2 row 1 (l level 1)
  link_mass: 0.1             # kg, paper 002 Table 2 row 1 (m level 1)
  # Paper 002 does not give the link inertia: a uniform rod, m l^2 / 12
  # (5.3e-5 kg m^2), the usual choice for a slender module.
  link_inertia: rod
  # Paper 002 eqs 9-10 place the CoM at d_i from the joint without a value:
  # the middle of the link (uniform rod).
  com_offset: center
  plane: horizontal          # paper 002: serpentine crawling on flat ground

environment:
  gravity: 9.81              # m/s^2; sets the normal load m g of each link
  ground:
    model: coulomb           # paper 002 eq 15
    mu_t: 0.01               # paper 002: mu_t = 0.01 (tangential, wheels along the link)
    mu_n: 0.55               # paper 002: mu_n = 0.55 (normal)
    # Paper 002 names the threshold v_c of eq 15 but gives no value. 1 mm/s is
    # under 1 % of the speed of the body along the curve (0.16 m/s), so the
    # law is Coulomb wherever a link really slides, and it keeps the linear
    # band resolvable: its time constant v_c / (mu_n g) = 1.9e-4 s is above
    # the RK4 stability limit of dt / 2.78 = 3.6e-5 s at dt = 1e-4 s.
    v_threshold: 0.001

gait:
  type: serpenoid            # paper 002 eqs 1-5
  alpha: 0.4                 # rad, initial winding angle, Table 2 row 1
  K_n: 1                     # undulations along the body, Table 2 row 1
  body_length: 0             # 0 = the sum of the links, L = 16 x 0.08 = 1.28 m (paper 002: L = total length)
  # Paper 002 does not give the speed s' of travel along the curve. 0.16 m/s
  # (0.125 body lengths per second) makes the gait period L / (K_n s') = 8 s,
  # a slow crawl typical of wheeled snake robots of this size, with joint
  # rates of about 0.12 rad/s (2 alpha sin(K_n pi / n) 2 K_n pi s' / L).
  speed: 0.16
  accel: 0                   # constant s' (paper 002 eq 5 with s'' = 0)
  profile_T: 8               # unused while accel = 0

controller:
  # Paper 002 drives the joints kinematically (eqs 3-5 are the input; eq 13
  # gives the torques that realise them), so the joints are made to follow
  # the serpenoid exactly: computed torque (collocated feedback
  # linearisation), with the run starting on the reference.
  type: computed_torque
  # Paper 002 gives no gains; these are paper 001's (eq 23: k_p = 20, k_d = 5).
  # Starting on the reference, they only correct round-off.
  kp: 20                     # 1/s^2
  kd: 5                      # 1/s
  tau_limit: 0               # no torque limit (paper 002 states none)

integrator:
  # Dormand-Prince 5(4) at rtol 1e-6, atol 1e-8 (dt: its first step): every
  # metric within 1e-4 of RK4 at 1.25e-5 s, 3.9 times cheaper than RK4 at
  # 1e-4 s (docs/convergence.md; --set integrator.method=rk4 runs RK4 at 1e-4 s)
  method: dormand_prince
  dt: 1.0e-4
  rtol: 1.0e-6
  atol: 1.0e-8

initial:
  pose: [0, 0, 0]            # tail at the origin, tail link along +x
  joints: reference          # on the serpenoid at t = 0
  base_velocity: zero_momentum   # released at rest: zero linear and angular momentum

run:
  # Paper 002 does not give the simulated time: two whole gait periods (2 x 8 s).
  duration: 16

output:
  rate: 100                  # Hz of trajectory rows
  # forward: the initial tail-to-head direction (the default)
