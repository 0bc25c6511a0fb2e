# The thesis's three tests (Pruebas 1-3): queries, obstacle sets, menu defaults, and the thesis's own
# results (Tables 3.1-3.4) that our runs are set beside. Coordinates in metres, frame "map".
# Thesis lengths are in metres (its tables say "px/m"); its times are minutes of wall clock measured
# while every node was drawn in Rviz (so mostly drawing, not planning).
goal_range: [-6.0, 6.0]   # the menu's goal coordinates ("Coordenada fuera del rango" outside), m
pruebas:
  1:
    name: Prueba_1_Obstaculos_Fijos
    obstacles: prueba1
    queries: {r1: {start: [3.0, -2.0], goal: [-2.5, -0.5]}, r2: {start: [2.0, 3.0], goal: [-0.5, -4.0]}}
    rrt: {sigma: 0.7, iterations: 1000}
    prm: {iterations: 1000}
  2:
    name: Prueba_2_Obstaculos_Aleatorios
    obstacles: prueba2       # + three digits 1-7 drawn by the menu, e.g. prueba2:4,1,7
    queries: {r1: {start: [0.0, -1.5], goal: [5.0, -4.5]}, r2: {start: [-5.0, -1.0], goal: [-3.0, 4.5]}}
    rrt: {sigma: 0.9, iterations: 1000}
    prm: {iterations: 1000}
    thesis_draw: [4, 1, 7]   # consistent with Table 3.2 (a draw with digit 5 makes r1's path >= 8.4 m)
  3:
    name: Prueba_3_Laberinto
    obstacles: prueba3                                     # RRT: the whole maze
    obstacles_prm: {r1: prueba3_prm_r1, r2: prueba3_prm_r2} # PRM: one stage and region per robot
    queries: {r1: {start: [1.0, -2.0], goal: [-1.0, 4.5]}, r2: {start: [5.5, -1.5], goal: [-3.0, -3.5]}}
    rrt: {sigma: 0.9, iterations: 1000}
    prm: {iterations: 100, early_stop: false}             # the thesis's tests 41/42: all n samples (Table 3.4)
    sweep_rrt_sigma: [0.9, 0.7, 0.5, 0.3]
    sweep_prm_iterations: {r1: [90, 120, 150], r2: [50, 70, 100]}

thesis_results:
  1:
    - {alg: RRT, robot: r1, iterations: 18,  nodes: 10,  length: 6.82,  minutes: 0.04}
    - {alg: RRT, robot: r2, iterations: 45,  nodes: 21,  length: 11.71, minutes: 0.10}
    - {alg: PRM, robot: r1, iterations: 136, nodes: 136, length: 5.89,  minutes: 1.90}
    - {alg: PRM, robot: r2, iterations: 68,  nodes: 68,  length: 16.43, minutes: 0.59}
  2:
    - {alg: PRM, robot: r1, iterations: 47,  nodes: 47,  length: 7.51, minutes: 0.34}
    - {alg: PRM, robot: r2, iterations: 51,  nodes: 51,  length: 6.71, minutes: 0.44}
    - {alg: RRT, robot: r1, iterations: 126, nodes: 35,  length: 7.45, minutes: 0.13}
    - {alg: RRT, robot: r2, iterations: 63,  nodes: 17,  length: 6.76, minutes: 0.07}
  3:
    - {alg: RRT, sigma: 0.9, robot: r1, iterations: 427,  nodes: 46,  length: 16.56, minutes: 0.89}
    - {alg: RRT, sigma: 0.9, robot: r2, iterations: 418,  nodes: 31,  length: 13.67, minutes: 0.82}
    - {alg: RRT, sigma: 0.7, robot: r1, iterations: 356,  nodes: 36,  length: 15.79, minutes: 0.19}
    - {alg: RRT, sigma: 0.7, robot: r2, iterations: 296,  nodes: 30,  length: 14.57, minutes: 0.71}
    - {alg: RRT, sigma: 0.5, robot: r1, iterations: 802,  nodes: 111, length: 16.99, minutes: 2.86}
    - {alg: RRT, sigma: 0.5, robot: r2, iterations: 638,  nodes: 56,  length: 14.75, minutes: 1.66}
    - {alg: RRT, sigma: 0.3, robot: r1, iterations: 1107, nodes: 187, length: 19.68, minutes: 7.43}
    - {alg: RRT, sigma: 0.3, robot: r2, iterations: 842,  nodes: 94,  length: 14.31, minutes: 3.43}
    - {alg: PRM, robot: r1, iterations: 90,  nodes: 90,  length: 15.03, minutes: 2.44}
    - {alg: PRM, robot: r1, iterations: 120, nodes: 120, length: 15.79, minutes: 4.09}
    - {alg: PRM, robot: r1, iterations: 150, nodes: 150, length: 17.76, minutes: 8.90}
    - {alg: PRM, robot: r2, iterations: 50,  nodes: 50,  length: 11.86, minutes: 0.68}
    - {alg: PRM, robot: r2, iterations: 70,  nodes: 70,  length: 13.08, minutes: 1.35}
    - {alg: PRM, robot: r2, iterations: 100, nodes: 100, length: 13.66, minutes: 2.55}
