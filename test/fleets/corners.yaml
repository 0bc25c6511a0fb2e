# Test data: four robots swap diagonal corners of a square around the thesis world's centre.
obstacles: prueba1
defaults:
  algorithm: rrt
  planner: {iterations: 1000, smooth: true, rrt: {sigma: 0.7}}
robots:
  - {name: r1, spawn: [0.6, 1.8, -2.0], goal: [-1.0, -1.2], planner: {seed: 1}}
  - {name: r2, spawn: [-1.0, 1.8, -1.1], goal: [0.6, -1.2], planner: {seed: 2}}
  - {name: r3, spawn: [-1.0, -1.2, 1.1], goal: [0.6, 1.8], planner: {seed: 3}}
  - {name: r4, spawn: [0.6, -1.2, 2.0], goal: [-1.0, 1.8], planner: {seed: 4}}
