# Test data: the thesis's Prueba 1 with a third robot, r3, crossing the maze.
obstacles: prueba1
defaults:
  algorithm: rrt
  planner: {iterations: 1000, smooth: true, rrt: {sigma: 0.7}}
robots:
  - {name: r1, spawn: [3.0, -2.0, 0.0], goal: [-2.5, -0.5], planner: {seed: 1}}
  - {name: r2, spawn: [2.0, 3.0, 0.0], goal: [-0.5, -4.0], planner: {seed: 2}}
  - {name: r3, spawn: [-4.5, 4.5, 0.0], goal: [4.5, -4.5], colour: [0.0, 0.45, 1.0], planner: {seed: 3}}
