# Paper 003, Fig. 10: the valve sequence written as a table of states, the
# form a lab types in from its controller's activation table (valve command
# (b) of issue 11). DRAFT: the keys under robot.actuators.valves.table are
# proposed (docs/muscle.md); the scenario reader does not read them yet
# (hence experiments/drafts/, see paper003_locomotion.yaml).
#
# Everything but the valves is paper003_locomotion.yaml (same robot, ground,
# integrator); only the differing keys are listed. The six rows are the
# wave_sign sequence of that file sampled at the middle of each sixth of a
# period (joint i, phase -(i-1) pi/3: tail to head), so this table drives the
# robot the same way, switched on a T/6 grid.
name: paper003_valve_table
description: "Paper 003 Fig. 10 style activation table, six states per 0.9226 s cycle, tail to head"
base: paper003_locomotion.yaml   # proposed: inherit every other key

robot:
  actuators:
    type: pneumatic_muscle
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
