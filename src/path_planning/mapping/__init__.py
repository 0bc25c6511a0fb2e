"""Laser mapping (the thesis's gmapping step), ROS-free: log-odds occupancy grid with vectorized ray
casting (``grid``), correlative scan-to-map pose correction (``matcher``), multi-robot fusion
(``mapper``), map quality against the world (``metrics``), waypoint exploration (``exploration``)
and an offline simulator loop (``offline``). Map files are read and written by ``path_planning.mapio``."""
