# The Willow Garage floor plan of stage_ros (0.1 m per pixel, 54.0 m x 58.7 m), simplified as
# thesis 6.2 did: the furniture of the room x 21.2-31.0 m, y 14.6-21.2 m is removed so that
# heap and tower have free space around them (mission_world.yaml). Made from
# /work/shared/maps/willow-full.pgm by clearing that rectangle; walls elsewhere unchanged.
image: willow_simple.pgm
resolution: 0.1
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
