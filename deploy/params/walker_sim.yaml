# Parameters for deploy/walker_sim.yaml and the walker of deploy/sim.yaml: the department
# floor, a compliant simulated user, and a loop of three goals (docs/walker_sim.md has the
# user's routes between them).
walker_can_sim:
  map: deploy/maps/department_floor.yaml
  start: [10.0, 7.0, 0.0]
  user: compliant
  seed: 1
walker_arbitration:
  map: deploy/maps/department_floor.yaml
  start: [10.0, 7.0, 0.0]
  mode: 1
walker_goal_sequencer:
  goals: [35.0, 12.0, 0.0, 24.0, 17.0, 0.0, 10.0, 7.0, 0.0]
  reach_radius_m: 0.6
  dwell_s: 3.0
  # Simulation only: the sequencer stands in for the operator who switches the drives on.
  enable_drives: true
