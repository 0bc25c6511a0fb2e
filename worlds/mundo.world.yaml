# The thesis kept its planners inside [-6, 6]^2 m (its code's constant): explicit, so Tables 3.x stay as they were
bounds: [-6.0, 6.0, -6.0, 6.0]
