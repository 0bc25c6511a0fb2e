# Planner defaults: the thesis's values (§2.3; shared/reference/thesis_world.yaml planner_parameters).
# Loaded by path_planning.params.load_params; an unknown key or out-of-range value is an error.
# Every planner's own parameters (with units and ranges): `rosrun path_planning plan --list-planners`;
# a section named after a planner (e.g. `rrt_connect: {sigma: 1.0}`) sets them here.
algorithm: rrt_connect  # a registered planner (plan --list-planners); the thesis's: rrt | prm
iterations: null        # sample budget n; null: the planner's own (the thesis's 1000 for rrt and prm)
seed: null              # integer for a reproducible run; null draws one (reported in the result)
clearance: 0.3          # m, "espacioRutaParedes": every obstacle grown by this on every side
extraction: astar       # astar (the thesis's own recommendation, §3.3) | thesis (greedy KD-tree walk; rrt, prm)
smooth: false           # shortcut smoothing of the extracted path (stays in free space)
smooth_iterations: 200  # random shortcut attempts when smoothing
region: null            # sampling region [x_min, x_max, y_min, y_max]; null = the world bounds [-6, 6]^2
precheck: true          # coarse free-space connectivity test: infeasible queries end at once (INFEASIBLE)
time_limit: null        # s, time budget besides the iterations (whichever ends first); null: none
clock: cpu              # what time_limit measures: cpu (process time) | wall
stop_at_first: false    # anytime planners (rrt_star, informed_rrt_star, prm_star, bit_star, aps): stop at the first solution
cost_target: null       # m, anytime planners stop once the path is this short; null: use the whole budget
rrt:
  sigma: 0.8            # m, step length, range [0.1, 0.9]
  goal_bias: 0.1        # probability of steering toward the goal
  goal_radius: 1.5      # m, link the goal when a new node is this close with a free segment
  walk_radius: 1.5      # m, search radius of the thesis's greedy walk (extraction: thesis)
prm:
  sample_clearance: 0.4 # m, samples clear every obstacle by this
  neighbours: 4         # links per sample to its nearest collision-free neighbours
  goal_radius: 1.0      # m, stop sampling when a sample lands this close to the goal (free segment)...
  min_samples: 40       # ...after more than this many samples
  early_stop: true      # the thesis's stop near the goal; false: always draw the whole budget
  expand: false         # extension, not the thesis: keep sampling until start and goal connect
  walk_radius: 1.5      # m, search radius of the thesis's greedy walk (extraction: thesis)
