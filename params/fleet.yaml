# The fleet: one entry per robot. `rosrun path_planning fleet params/fleet.yaml` (or
# `roslaunch path_planning bringup.launch fleet:=FILE`) generates the per-robot launch file and rviz
# config from it and runs them. The default of bringup.launch: the thesis's two robots with Prueba 1's queries.
#
# Fleet keys: world (SDF; default worlds/mundo.world), map (map_server YAML; default maps/mapa.yaml),
# obstacles (virtual obstacle set of params/obstacles.yaml), defaults (robot keys for every robot),
# robots. Robot keys: name, spawn [x, y, yaw], goal [x, y] (omit: wait for a goal from rviz or
# move_base), colour [r, g, b] in [0, 1], priority (lower goes first; default: the order here),
# algorithm (rrt | prm | visibility), obstacles, planner (any key of params/planner.yaml, nested as
# there: {iterations: 1000, rrt: {sigma: 0.7}}). Relative paths are taken from this file's folder.
obstacles: prueba1
defaults:
  algorithm: rrt
  planner: {iterations: 1000, rrt: {sigma: 0.7}}
robots:
  - name: r1
    spawn: [3.0, -2.0, 0.0]
    goal: [-2.5, -0.5]
    colour: [1.0, 0.0, 0.0]
    planner: {seed: 1}
  - name: r2
    spawn: [2.0, 3.0, 0.0]
    goal: [-0.5, -4.0]
    colour: [0.0, 0.0, 0.0]
    planner: {seed: 2}
