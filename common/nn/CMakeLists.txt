# nn: MLPs, the GRU core, the row-exact inference kernels, the actor-critic pair, the running normaliser,
# optimizers, the network options.
# May depend on: base, config; Eigen.
dronerl_folder_library(dronerl_nn dronerl_config Eigen3::Eigen)
# Inference's arithmetic must be the same on every path and CPU (see the file's header).
set_source_files_properties(affine_rows.cc gru.cc PROPERTIES COMPILE_OPTIONS "-O3;-ffp-contract=off")
