# Paper 004 ("Analysis of creeping locomotion of a snake-like robot"),
# simulation two: torque to motion. Each joint gets the open-loop torque of
# eq 14, tau_i = tau_max sin(2 pi i / n - omega t); the forward dynamics
# (eq 12) give the motion, and the paper reports that the snake creeps forward.
#
# Run it:  snakesim run experiments/paper004_torque_wave.yaml
name: paper004_torque_wave
description: "Paper 004 simulation two: travelling torque wave (eq 14, tau_max 0.8 N m), mu_t 0.001, mu_n 0.9"

robot:
  links: 20                  # paper 004: the robot of simulation one (20 links)
  # Paper 004's Table I is lost in the text: the same choice as
  # paper004_case1.yaml (l = 0.1 m, m = 1 kg), for the same reasons. With
  # 0.1 kg links the same 0.8 N m throws the light body about. Without joint
  # limits (paper 004 gives none) the joints turn through many turns and the
  # body crosses itself; the ledger (docs/reproduction.md, paper 004
  # simulation two) runs it with none and with robot.joint_limit 60 and 30 deg
  # and says whether it creeps.
  link_length: 0.1
  link_mass: 1.0
  link_inertia: rod          # not in paper 004: uniform rod
  com_offset: center
  plane: horizontal

environment:
  gravity: 9.81
  ground:
    model: coulomb_static    # paper 004 eq 4
    mu_t: 0.001              # paper 004 simulation two
    mu_n: 0.9                # paper 004 simulation two
    f_static_t: 5            # N, paper 004 simulation two
    l_t: 1.0e-5              # m, paper 004 simulation two
    f_static_n: 0            # N, paper 004 simulation two
    l_n: 0                   # m, paper 004 simulation two
    damping_t: 0             # paper 004 gives none
    damping_n: 0
    # sign(v) regularised below 1 mm/s (paper 004 uses sign(v) as is);
    # v / (mu_n g) = 1.1e-4 s, resolvable by RK4 at dt = 1e-4 s.
    v_threshold: 0.001

gait:
  type: torque_wave          # paper 004 eq 14
  tau_max: 0.8               # N m, paper 004
  # omega is lost in the text of eq 14. 3 rad/s (a period of 2.1 s) is of the
  # order of the serpenoid's joint frequency in simulation one at full speed
  # (s'_max K_n / L = 0.8 / 2 Hz, 2.5 rad/s).
  omega: 3

controller:
  type: open_loop            # paper 004 simulation two: torque input only

integrator:
  method: rk4
  dt: 1.0e-4

initial:
  pose: [0, 0, 0]
  # no joint reference for a torque gait: start straight and at rest
  joints: straight
  base_velocity: zero
run:
  # not in paper 004: 10 s, about five periods of the torque wave.
  duration: 10

output:
  rate: 100
