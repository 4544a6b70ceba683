# A 20 m x 20 m empty room (0.2 m walls) with one 0.4 m pillar at (5.2, 10.5) m, where robot
# position 2 at heap block c of dispatch_room_world.yaml stands. Map origin at the room's corner.
image: dispatch_room.pgm
resolution: 0.05
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
