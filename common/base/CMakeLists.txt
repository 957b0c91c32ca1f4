# base: the Status type, the thread team, idle-priority threads, child processes and stop
# signals.
# May depend on: the C++ standard library only.
dronerl_folder_library(dronerl_base Threads::Threads)
