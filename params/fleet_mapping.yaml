# The thesis's two robots where its launch file spawns them, without goals: the default fleet of
# sim.launch (the simulator alone) and of mapping.launch (the gmapping step; the explorer sends the
# goals). Keys as in params/fleet.yaml; the planner values are those the mapping planners had.
obstacles: none
defaults:
  algorithm: rrt
  planner: {iterations: 1000, rrt: {sigma: 0.8}}
robots:
  - name: r1
    spawn: [0.0, 0.0, 0.0]
    colour: [1.0, 0.0, 0.0]
    planner: {seed: 1}
  - name: r2
    spawn: [2.11, 2.44, 0.0]
    colour: [0.0, 0.0, 0.0]
    planner: {seed: 2}
