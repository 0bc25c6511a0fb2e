# Virtual obstacles (Rviz and planners only, not in the simulator) and the obstacle sets of the
# thesis's three tests. Transcribed from the thesis (shared/reference/thesis_world.yaml).
# cx, cy: centre [m]; w, h: full sizes along x and y [m].
obstacles:
  obst0:  {cx: -0.625, cy: -2.725, w: 1.95, h: 0.45}
  obst1:  {cx: -1.750, cy:  0.200, w: 0.30, h: 0.50}
  obst2:  {cx: -0.700, cy:  0.100, w: 2.00, h: 0.30}
  obst3:  {cx: -1.750, cy: -0.350, w: 0.30, h: 1.60}
  obst4:  {cx:  1.800, cy: -1.700, w: 0.30, h: 1.60}
  obst5:  {cx: -3.750, cy:  1.050, w: 0.30, h: 1.60}
  obst6:  {cx:  4.450, cy:  2.900, w: 0.30, h: 2.40}
  obst7:  {cx:  2.430, cy:  4.000, w: 4.35, h: 0.30}
  obst8:  {cx:  5.700, cy: -0.150, w: 0.30, h: 11.58}
  obst9:  {cx:  3.500, cy: -1.100, w: 0.30, h: 3.00}
  obst10: {cx: -0.550, cy: -1.300, w: 2.10, h: 0.30}
  obst11: {cx:  0.500, cy: -1.825, w: 0.30, h: 1.35}
  obst12: {cx:  3.275, cy: -2.650, w: 0.75, h: 0.30}
  obst13: {cx:  4.605, cy:  0.250, w: 2.50, h: 0.30}
  obst14: {cx:  1.000, cy:  5.500, w: 9.50, h: 0.30}
  obst15: {cx:  1.000, cy: -5.800, w: 9.50, h: 0.30}
  obst16: {cx: -3.750, cy: -4.350, w: 0.30, h: 3.20}
  obst17: {cx: -3.750, cy:  4.900, w: 0.30, h: 1.50}
  obst18: {cx:  5.000, cy: -4.800, w: 1.30, h: 1.80}
  obst19: {cx:  4.150, cy:  3.000, w: 0.30, h: 2.00}
  obst20: {cx:  2.275, cy:  4.000, w: 4.05, h: 0.30}
  obst21: {cx:  1.700, cy: -4.500, w: 2.10, h: 0.30}
  obst22: {cx:  2.750, cy: -4.125, w: 0.30, h: 1.05}
  obst23: {cx: -2.500, cy: -5.000, w: 2.70, h: 1.60}
  obst24: {cx: -2.000, cy: -2.500, w: 4.00, h: 0.80}
  obst25: {cx:  4.600, cy: -1.600, w: 1.00, h: 2.30}
  obst26: {cx:  1.000, cy: -1.500, w: 4.00, h: 0.80}
  obst27: {cx:  0.000, cy: -0.500, w: 6.30, h: 0.80}

# Prueba 2: the menu draws three digits 1-7 (repeats possible); each digit adds these obstacles.
prueba2_choices:
  1: [obst5]
  2: [obst1, obst3]
  3: [obst1, obst2]
  4: [obst0]
  5: [obst4]
  6: [obst7]
  7: [obst6]

# Named sets. A set is a list of obstacle names, or a mapping with 'obstacles' and a sampling 'region'.
# 'prueba2:4,1,7' (any digits) is built from prueba2_choices.
sets:
  prueba1: []
  prueba2_all: [obst5, obst1, obst3, obst2, obst0, obst4, obst7, obst6]   # all seven at once: r1 is closed in
  # Prueba 3, the maze (RRT). The thesis's code drew obst12 but left it out of its collision list;
  # we keep what is drawn.
  prueba3: [obst0, obst5, obst1, obst2, obst14, obst8, obst9, obst10, obst11, obst12, obst13,
            obst15, obst16, obst17, obst18, obst19, obst20, obst21, obst22, obst23]
  # Prueba 3 with PRM: one stage per robot, each with its own obstacles and sampling region (the
  # thesis text's regions; the thesis's code assigned them to local variables and never used them).
  prueba3_prm_r1:
    obstacles: [obst5, obst1, obst2, obst14, obst8, obst9, obst10, obst11, obst12, obst13, obst17,
                obst19, obst20, obst24, obst25]
    region: {x_min: -5.5, x_max: 5.5, y_min: -2.5, y_max: 5.5}
  prueba3_prm_r2:
    obstacles: [obst0, obst8, obst9, obst12, obst13, obst15, obst16, obst18, obst21, obst22,
                obst23, obst26, obst27]
    region: {x_min: -5.5, x_max: 5.5, y_min: -5.5, y_max: 2.0}
