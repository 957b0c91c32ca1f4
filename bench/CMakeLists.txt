# bench: the benchmarks behind `dronerl bench ...`, each printing JSON figures; not tests.
# May depend on: everything but tools/.
dronerl_folder_library(bench learner worker)
