# Parameters for deploy/sim.yaml's semantic priors (instance: {parameter: value}).
# The shipped campus map is not the department floor the walker drives on: it is published
# in a frame of its own, and walker_arbitration refuses priors outside its "map" frame
# (counted as priors_rejected) instead of putting the campus's stop mass on the floor.
semantic_map_publisher:
  frame_id: campus
