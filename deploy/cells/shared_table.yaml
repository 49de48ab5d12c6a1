# The thesis's set-up (ch. 5.4) as the evaluation's default cell: a person and a UR5e face
# each other across one table and both do pick-and-place, each on their own side, with one
# shared fixture in the middle where their work meets now and then. World frame as the
# skeleton generator's (skeleton_player): x to the person's right, y forward from the person
# towards the robot, z up, metres; the floor is z = 0, the seated person's pelvis near the
# origin. Format: docs/manipulator_planner.md.
#
# Placed from the synthetic operator (components/skeleton_forecaster/src/synthetic.cpp): the
# person's bins reach y = 0.30 + 0.42 + bench offset ≤ 0.07 ≈ 0.79 m, its unscripted reaches
# y ≈ 0.84 m. The robot's own tray and output sit 0.55 m beyond that (y = 1.35 m), beyond
# the protective separation distance at the arm's cruising speed near them; the shared
# fixture sits 0.26 m beyond the nearest bins (y = 1.05 m), inside S_p at speed — that is
# where the planner has to time its visits around the person. (thesis_cell.yaml, the
# earlier cell, puts the robot's locations 0.13–0.3 m from the bins: every motion conflicts.)
name: shared_table

robot:
  # Upside-down above the robot's half of the table, 1.45 m from the person's edge.
  mount: {xyz: [0.0, 1.45, 1.55], rpy_deg: [180, 0, 0]}
  # A parallel gripper: TCP 0.15 m beyond the flange.
  tool: {length: 0.15, radius: 0.045}
  limits:
    # UR5e ranges are ±360°; the elbow is limited to ±180° for planning (ur-protocols.md).
    position_min_deg: [-360, -360, -180, -360, -360, -360]
    position_max_deg: [360, 360, 180, 360, 360, 360]
    speed_deg_s: [180, 180, 180, 180, 180, 180]       # UR5e maximum
    acceleration_deg_s2: [80, 80, 80, 80, 80, 80]     # ≈ 1.4 rad/s², URScript movej default
  # Elbow folded 139.5° (not more: at 154° the wrist capsules touch the upper arm's).
  home_deg: [-131.8, -92.5, 139.5, 43.0, -90.0, 41.8]
  locations:
    - {name: robot_tray, kind: pick, xyz: [-0.30, 1.35, 0.80], rpy_deg: [180, 0, 0]}
    - {name: robot_output, kind: place, xyz: [0.30, 1.35, 0.80], rpy_deg: [180, 0, 0]}
    - {name: shared_fixture, kind: place, xyz: [0.0, 1.05, 0.82], rpy_deg: [180, 0, 0]}

table: {size: [1.6, 1.6, 0.04], xyz: [0.0, 1.0, 0.72]}  # top at z = 0.74, y from 0.2 to 1.8

obstacles:
  # The gantry beam the robot hangs from, across the table above its base.
  - {name: gantry_beam, box: {size: [1.40, 0.20, 0.10], xyz: [0.0, 1.45, 1.65]}}
  # A parts feeder and a rack standing on the robot's half of the table.
  - {name: feeder, cylinder: {radius: 0.08, length: 0.25, xyz: [0.60, 1.45, 0.865]}}
  - {name: parts_rack, box: {size: [0.20, 0.20, 0.20], xyz: [-0.62, 1.45, 0.84]}}

person:
  # Where the person's body may be: the near side of the table and above it.
  working_area: {size: [1.8, 1.35, 2.0], xyz: [0.0, 0.175, 1.0]}
  # The skeleton generator's workbench (components/skeleton_forecaster/src/synthetic.cpp).
  locations:
    - {name: bin_1, kind: pick, xyz: [-0.45, 0.60, 0.82]}
    - {name: bin_2, kind: pick, xyz: [-0.25, 0.72, 0.82]}
    - {name: bin_3, kind: pick, xyz: [0.25, 0.72, 0.82]}
    - {name: bin_4, kind: pick, xyz: [0.45, 0.60, 0.82]}
    - {name: fixture, kind: place, xyz: [0.0, 0.52, 0.84]}
    - {name: output, kind: place, xyz: [0.55, 0.35, 0.79]}
