# Paper 000, Figs. 1 and 7: the flat-ground run on the low-friction surface (mu = 0.40).
# Paper: 0.82 is 13.7 % faster than 0.40 in simulation; head-joint spring torque
# negative peaks 16.3 % larger on 0.40.
# Values the paper gives are marked "paper"; every other value says why it was chosen.
name: paper000_flat_mu040
description: 6-link SEA snake, pedal wave A_p = pi/4, omega = pi, eta = -2.2 pi/5, motor PD 30/15, flat ground
robot:
  links: 6                    # paper
  link_length: 0.07           # paper, m
  link_mass: 0.1              # paper, kg
  # paper leaves the link inertia out: uniform rod m L^2 / 12 = 4.08e-5 kg m^2
  # (a servo module is a near-uniform box; sensitivity x0.5 / x2 in docs/pedal_wave.md)
  link_inertia: rod
  plane: vertical             # paper: XZ plane, gravity in the plane
  actuators:
    type: series_elastic
    rotor_mass: 0.02          # paper, kg (at each joint)
    # paper leaves the rotor inertia out: 0.02 kg as a solid cylinder of radius 5 mm,
    # J = m r^2 / 2 = 2.5e-7 kg m^2 (reflected through the gear: n^2 J = 0.016 kg m^2)
    rotor_inertia: 2.5e-7
    gear: 255                 # paper
    # paper leaves K out: 5 N m/rad deflects 3.4 deg under the ~0.3 N m that lifts
    # three links, readable by the magnetic encoder of paper 000 Fig. 2
    stiffness: 5.0
    damping: 0.0              # paper models a pure spring
environment:
  gravity: 9.81
  ground: {model: none}       # friction comes from the contact law below
  terrain:
    ground: flat
    contact:
      k: 350                  # paper, N/m
      d: 15                   # paper, N s/m
      # paper: the low-friction surface of Fig. 1 / Fig. 7 (compare paper000_flat.yaml, 0.82)
      mu: 0.40
      # paper uses sign(); regularised linearly below 2 mm/s, a tenth of the gait's
      # ~2 cm/s speed (sensitivity x0.5 / x2 in docs/pedal_wave.md)
      v_reg: 0.002
      mode: points_2n1        # paper: link centres, joints, head and tail tips
      radius: 0.0             # paper: the points themselves
gait:
  type: pedal_wave            # paper eq 1
  A_p: 0.7853981633974483     # paper, pi/4 rad
  omega: 3.141592653589793    # paper, pi rad/s
  eta: -1.3823007675795091    # paper, -2.2 pi / 5 rad
controller:
  type: motor_pd              # paper eq 33
  kp: 30                      # paper, N m/rad (output side)
  kd: 15                      # paper, N m s/rad
integrator:
  # paper: step 1e-4 s. Semi-implicit Euler at that step agrees with RK4 to 0.2 %
  # in the mean speed (docs/pedal_wave.md) at a quarter of the cost
  method: semi_implicit_euler
  dt: 1.0e-4
initial:
  pose: [0.0, 0.0, 0.0]       # paper does not say: straight, at rest, on the ground
  joints: straight
  base_velocity: zero
run:
  duration: 20.0              # paper does not say: 10 gait periods
output:
  rate: 100
  forward: [1.0, 0.0]
