# Parameters for deploy/sim.yaml's arm and planner (instance: {parameter: value}).
# The simulated UR5e starts at the cell's home (deploy/cells/shared_table.yaml, the planner's default;
# home_deg [-131.8, -92.5, 139.5, 43.0, -90.0, 41.8]), where the planner's task loop begins.
ur_sim:
  initial_q: [-2.300344, -1.614430, 2.434734, 0.750492, -1.570796, 0.729548]
manipulator_planner:
  planner: stop_and_go
