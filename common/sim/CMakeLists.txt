# sim: the env interface and factory, the town and its routes, collisions, drone dynamics,
# range sensors (Bullet ray tests), the exact ray caster of the depth grid and the LiDAR, the
# drone env, CartPole, and the options of all of them (the env section).
# May depend on: base, config; Eigen, Bullet.
dronerl_folder_library(dronerl_sim dronerl_config Eigen3::Eigen dronerl_bullet)
