# Parameters for deploy/sim.yaml's arm and planner (instance: {parameter: value}).
# The simulated UR5e starts at the cell's home (deploy/cells/shared_table.yaml, the planner's default;
# home_deg [-153, -95, 154, 31, -90, 63]), where the planner's task loop begins.
ur_sim:
  initial_q: [-2.670354, -1.658063, 2.687807, 0.541052, -1.570796, 1.099557]
manipulator_planner:
  planner: stop_and_go
