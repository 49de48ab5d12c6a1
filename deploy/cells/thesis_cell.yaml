# The thesis's cell (ch. 5.4): a person and a UR5e face each other across a table and both do
# pick-and-place. World frame as the skeleton generator's (skeleton_player): x to the
# person's right, y forward from the person towards the robot, z up, metres; the floor is
# z = 0, the seated person's pelvis near the origin. Format: docs/manipulator_planner.md.
name: thesis_cell

robot:
  # Upside-down above the far half of the table: base frame z points at the floor.
  mount: {xyz: [0.0, 1.05, 1.55], rpy_deg: [180, 0, 0]}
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
    - {name: robot_tray, kind: pick, xyz: [-0.30, 0.95, 0.80], rpy_deg: [180, 0, 0]}
    - {name: robot_output, kind: place, xyz: [0.30, 0.95, 0.80], rpy_deg: [180, 0, 0]}
    - {name: shared_fixture, kind: place, xyz: [0.0, 0.70, 0.82], rpy_deg: [180, 0, 0]}

table: {size: [1.6, 1.0, 0.04], xyz: [0.0, 0.70, 0.72]}  # top at z = 0.74

obstacles:
  # The gantry beam the robot hangs from, above its base.
  - {name: gantry_beam, box: {size: [0.20, 1.40, 0.10], xyz: [0.0, 1.05, 1.65]}}
  # A parts feeder and a rack standing on the robot's half of the table.
  - {name: feeder, cylinder: {radius: 0.08, length: 0.25, xyz: [0.60, 1.05, 0.865]}}
  - {name: parts_rack, box: {size: [0.20, 0.20, 0.20], xyz: [-0.62, 1.05, 0.84]}}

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
