# config: every options struct, the Visit-based YAML reader/writer and --set overrides, Config.
# May depend on: base; yaml-cpp.
dronerl_folder_library(dronerl_config dronerl_base yaml-cpp)
