# plan: occupancy grids, 8-connected grid A*, the Moving AI map and scenario reader.
# May depend on: base; the C++ standard library.
dronerl_folder_library(dronerl_plan dronerl_base)
