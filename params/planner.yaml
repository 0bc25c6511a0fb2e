# Planner defaults: the thesis's values (§2.3; shared/reference/thesis_world.yaml planner_parameters).
# Loaded by path_planning.params.load_params; an unknown key or out-of-range value is an error.
algorithm: rrt          # rrt | prm | visibility (exact shortest path at the clearance, the reference)
iterations: 1000        # sample budget n
seed: null              # integer for a reproducible run; null draws one (reported in the result)
clearance: 0.3          # m, "espacioRutaParedes": every obstacle grown by this on every side
extraction: astar       # astar (the thesis's own recommendation, §3.3) | thesis (greedy KD-tree walk)
smooth: false           # shortcut smoothing of the extracted path (stays in free space)
smooth_iterations: 200  # random shortcut attempts when smoothing
region: null            # sampling region [x_min, x_max, y_min, y_max]; null = the world bounds [-6, 6]^2
precheck: true          # coarse free-space connectivity test: infeasible queries end at once with a reason
rrt:
  sigma: 0.8            # m, step length, range [0.1, 0.9]
  goal_bias: 0.1        # probability of steering toward the goal
  goal_radius: 1.5      # m, link the goal when a new node is this close with a free segment
prm:
  sample_clearance: 0.4 # m, samples clear every obstacle by this
  neighbours: 4         # links per sample to its nearest collision-free neighbours
  goal_radius: 1.0      # m, stop sampling when a sample lands this close to the goal (free segment)...
  min_samples: 40       # ...after more than this many samples
  expand: false         # extension, not the thesis: keep sampling until start and goal connect
  early_stop: true      # the stopping rule above (Pruebas 1-2); false samples all n (the thesis's Prueba 3)
