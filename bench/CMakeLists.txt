#Benchmarks that print JSON figures(run through `dronerl bench...`), not tests.
dronerl_folder_library(bench learner worker common)
