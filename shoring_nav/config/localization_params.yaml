# Particle filter parameters (AMCL's names and defaults).
global_frame_id: map
odom_frame_id: odom
base_frame_id: base_link
min_particles: 100
max_particles: 5000
kld_err: 0.01
kld_z: 0.99
resampling: kld              # or fixed (always max_particles)
update_min_d: 0.2
update_min_a: 0.5236
resample_interval: 2
odom_alpha1: 0.2
odom_alpha2: 0.2
odom_alpha3: 0.2
odom_alpha4: 0.2
laser_z_hit: 0.95
laser_z_rand: 0.05
laser_sigma_hit: 0.2
laser_likelihood_max_dist: 2.0
laser_max_beams: 30
transform_tolerance: 0.1
