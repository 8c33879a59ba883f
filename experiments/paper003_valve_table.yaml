# Paper 003, Fig. 10: the valve sequence written as a table of states, the
# form a lab types in from its controller's activation table (valve command
# (b) of issue 11).
#
# Everything but the valves is paper003_locomotion.yaml (same robot, ground,
# integrator; see the reasons there). The six rows are the wave_sign sequence
# of that file sampled at the middle of each sixth of a period (joint i, phase
# -(i-1) pi/3: tail to head), so this table drives the robot the same way,
# switched on a T/6 grid.
name: paper003_valve_table
description: "Paper 003 Fig. 10 style activation table, six states per 0.9226 s cycle, tail to head"

robot:
  links: 6                     # paper: 6 links, 5 joints
  # paper: 0.27 kg in all (about 90 g per two-link module, muscle 1.15 g),
  # lumped into equal links: 0.045 kg each
  link_mass: 0.045
  # paper leaves the link length out: 0.07 m, just above the 2 h2 = 63.5 mm
  # that the four muscle attachments of an inner link need (geometry below)
  link_length: 0.07
  link_inertia: rod            # paper leaves it out: uniform rod m L^2 / 12
  com_offset: center
  plane: horizontal            # paper: planar snake on flat ground
  actuators:
    type: pneumatic_muscle     # include/snakesim/actuators/pneumatic_muscle.hpp
    geometry:
      # The paper does not print h2, w, l. Chosen (docs/muscle.md, "Geometry")
      # so that a muscle of rest length 60.0 mm at 0 deg contracted to 46.7 mm
      # turns the joint to 30 deg (paper Figs 15-16): eq 3 at 0 deg gives
      # a = h2 - l sin(alpha) = 30 mm, at 30 deg b = w + l cos(alpha) = 21.744 mm.
      # from: contraction derives h2 and w from these lengths; from: dimensions takes h2 and w.
      from: contraction
      rest_length: 0.060       # m, default 0.060; paper Fig. 15 (60.0 mm at 0 kPa)
      contracted_length: 0.0467  # m, default 0.0467; paper Fig. 15 (46.7 mm at 200 kPa)
      contracted_angle: 0.5235987755982988  # rad, default pi/6; paper Fig. 16 (30 deg)
      l: 0.010                 # m, default 0.010; arm of the rotating side feature (paper Fig. 6, not dimensioned)
      alpha: 0.17453292519943295  # rad, default 10 deg; paper Fig. 17: held at about 10 deg
      # resulting h2 = 0.0317365 m, w = 0.0118960 m (half width: a 24 mm wide link)
    force_model:
      # paper eqs 34-37, natural logarithms with L in mm and P in kPa (the only
      # reading that gives F(60 mm, 200 kPa) = 26.2 N against 27.88 N measured)
      a: 0.07                  # 1/N, default 0.07; paper eq 35
      b: 4.2                   # ln(mm), default 4.2; paper eq 35
      c: 0.0113                # 1/N, default 0.0113; paper eq 36
      d: 0.07                  # default 0.07; paper eq 36
      # Pa, default 1000: below it F = 0 (ln P undefined at 0; with the paper's
      # values eq 37 gives no force below 4.5 kPa at 60 mm anyway)
      pressure_min: 1000
      # Pa, default 210000: the paper's supply (fitted 0-200 kPa); higher
      # pressures are clamped here; rejected beyond exp(a/c) = 490 kPa where eq 37 diverges
      pressure_max: 210000
      # m, default 0.075: longer muscles are clamped here (data span 46-60 mm;
      # the stretched antagonist at -30 deg is 69.2 mm)
      length_max: 0.075
    supply_pressure: 210000    # Pa, default 210000; paper sec. 4.3 (30 psi regulator)
    # s, default 0.1: paper sec. 4.3, pressurised and vented in 0.1 s at
    # 210 kPa, taken as the time constant of a first-order lag (the issue's
    # reading; 3 tau = 0.1 s is the other, its effect is in docs/muscle.md)
    time_constant: 0.1
    joint_limit: 0.5235987755982988  # rad, default pi/6; paper sec. 6.1: +-30 deg
    # N m/rad, default 20: 1 deg past the limit holds 0.35 N m, above the
    # 0.22 N m the muscles give (paper Figs 25-26); not in the paper
    stop_stiffness: 20
    # N m s/rad, default 0.04: about half of critical for the two links about the joint; not in the paper
    stop_damping: 0.04
    valves:
      command: table
      table:
        # [time s, 1L, 1R, 2L, 2R, 3L, 3R, 4L, 4R, 5L, 5R]; 1 open (supply), 0 vented.
        # Rows strictly time-ordered, width 1 + 2 (n-1): both checked (bad input, exit 2).
        rows:
          - [0.0, 1, 0, 0, 1, 0, 1, 0, 1, 1, 0]
          - [0.153767, 1, 0, 1, 0, 0, 1, 0, 1, 0, 1]
          - [0.307533, 1, 0, 1, 0, 1, 0, 0, 1, 0, 1]
          - [0.4613, 0, 1, 1, 0, 1, 0, 1, 0, 0, 1]
          - [0.615067, 0, 1, 0, 1, 1, 0, 1, 0, 1, 0]
          - [0.768833, 0, 1, 0, 1, 0, 1, 1, 0, 1, 0]
        repeat_period: 0.9226    # s: the table repeats; 0 holds the last row

environment:
  gravity: 9.81
  ground:
    model: coulomb             # paper 003 eqs 20-21: anisotropic Coulomb
    # paper 003 eqs 20-21 divide by |v|: the vector form
    form: vector
    # The paper gives no coefficients. Bare SLA resin links on a table: sliding
    # friction of plastics on wood or laminate is about 0.2-0.4; 0.3 along the
    # link. The paper assumes more friction across the links than along them
    # (sec. 3) but they carry no wheels or scales: a mild anisotropy,
    # mu_n = 0.5. The distance depends strongly on both (docs/muscle.md:
    # 129-1389 mm over the cases there); not tuned to the paper's 100 mm.
    mu_t: 0.3
    mu_n: 0.5
    # m/s: a tenth of the mm/s to cm/s slip speeds; x5 changes the distance by 0.2 %
    v_threshold: 0.001

gait:
  type: none                   # the valves are the gait

controller:
  type: open_loop              # no joint torques besides the muscles

integrator:
  method: rk4
  # 2e-4 s: 1e-4 and 5e-4 give the same distance to 0.01 mm (docs/muscle.md);
  # 2e-4 keeps RK4 stable for mu up to 1 with v_threshold 1 mm/s
  dt: 2.0e-4

initial:
  pose: [0, 0, 0]              # paper does not say: straight, at rest, muscles vented
  joints: straight
  base_velocity: zero

run:
  duration: 36                 # paper Fig. 27: 36 s

output:
  rate: 100
