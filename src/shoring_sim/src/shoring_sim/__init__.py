"""shoring_sim: the Bullet world that stands in for the shoring robot and its surroundings."""
