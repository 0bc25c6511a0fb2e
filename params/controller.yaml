# Point-offset path-following controller (thesis eq. 1.1-1.4), src/path_planning/control.py.
# The thesis used offset_l 0.5 m: at a corner the wheel axis then cuts 0.24-0.30 m inside the path
# (test_control.py measures it), into the 0.3 m clearance with a 0.1 m-radius robot. 0.1 m keeps the
# centre within 0.05 m of the path; the gain and the limits are the thesis's.
offset_l: 0.1            # m    (thesis 0.5)
kp: 0.5                  # 1/s  (thesis 0.5)
v_max: 0.22              # m/s  TurtleBot3 Burger
w_max: 2.84              # rad/s
v_ref: 0.2               # m/s  carrot speed along the path
waypoint_tolerance: 0.1  # m    the carrot waits while the offset point lags this far (thesis: next waypoint at 0.1 m)
goal_tolerance: 0.05     # m    arrived when the wheel axis is this close to the goal
decel: 0.25              # m/s^2 the carrot brakes to the goal (the robot does not overrun it when it stops)
turn_in_place: 1.2       # rad  heading error beyond which the robot turns on the spot
rate: 20.0               # Hz   control rate, sim time
