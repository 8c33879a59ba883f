# Paper 001, simulation study, CONTROL-ORIENTED model (eqs 14-21, from its
# ref. [44]): the base scenario of Figs. 4a-9a. The sweeps are those of
# experiments/paper001_complex.yaml (run by experiments/paper001_run_all.sh).
#
# Values the paper gives: N = 5, 10, 20; m = 0.6597 kg; c_t = 0.45, c_n = 5,
# mu_n = 0.4, lambda~ = 0.5, 20, 0.01; k_p = 20, k_d = 5; 30 s.
# Assumed, with the reason:
#  - l = link_length / 2 = 0.07 m, as in the complex model (Table 2 calls l
#    "the length of a link", but c_p = (c_n - c_t)/(2l) and k_1 = mu_n / l
#    follow Liljebaeck's model where l is the half-length).
#  - gait_scale 0.07 m/rad: the model's joint coordinates are lengths; a
#    joint angle phi moves the next link's CoM sideways by about l phi. With
#    gait_scale 1 (eq 22 applied unchanged to the lengths) alpha = 30 deg is a
#    0.52 m offset between 0.14 m links and the robot "swims" at ~50 m/s.
#  - the gait, the sweep ranges and the integrator: as in paper001_complex.yaml.
name: paper001_control_oriented
description: "Paper 001 control-oriented model (eqs 14-21), N 10, lateral undulation, alpha 30 deg, omega 120 deg/s, delta 40 deg"

model: control_oriented
robot:
  links: 10
  link_length: 0.14          # m, 2l
  link_mass: 0.6597          # kg
  plane: horizontal

environment:
  ground: {model: none}
  water:
    c_t: 0.45                # N s/m (paper 001)
    c_n: 5.0
    mu_n: 0.4                # kg
    lambda1: 0.5             # lambda~_1 (paper 001)
    lambda2: 20.0            # lambda~_2
    lambda3: 0.01            # lambda~_3
    gait_scale: 0.07         # m/rad (see above)

gait:
  type: sinusoid
  pattern: lateral_undulation
  alpha: 0.5235987756        # 30 deg
  omega: 2.0943951024        # 120 deg/s
  delta: 0.6981317008        # 40 deg
  phi0: 0

controller: {type: computed_torque, kp: 20, kd: 5}   # eq 20 with u_bar of eq 23

# dt_max 1 ms: the energy and torque metrics are sums over the steps, which rtol does not
# control; with the cap every metric is within 1e-6 of RK4 at 1.25e-5 s (without it, at
# rtol 1e-6, 2e-3 off; docs/convergence.md)
integrator: {method: dormand_prince, dt: 1.0e-4, rtol: 1.0e-3, atol: 1.0e-3, dt_max: 1.0e-3}
initial: {pose: [0, 0, 0], joints: reference}
run: {duration: 30}
output: {rate: 10, forward: initial}
