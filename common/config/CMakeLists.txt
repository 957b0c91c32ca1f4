# config: the Visit-based options machinery: field checks, the generic YAML reader and writer
# with --set overrides, and exact keys of options. No library's options live here.
# May depend on: base; yaml-cpp.
dronerl_folder_library(dronerl_config dronerl_base yaml-cpp)
