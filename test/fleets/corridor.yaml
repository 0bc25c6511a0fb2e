# Test data: a head-on swap through a corridor 0.8 m wide and 3 m long, the only passage.
world: ../worlds/corridor.world
obstacles: none
defaults:
  algorithm: rrt
  planner: {iterations: 2000, smooth: true, rrt: {sigma: 0.5}}
robots:
  - {name: r1, spawn: [-2.5, 0.0, 0.0], goal: [2.5, 0.0], planner: {seed: 1}}
  - {name: r2, spawn: [2.5, 0.0, 3.14159], goal: [-2.5, 0.0], planner: {seed: 2}}
