# Shared vocabulary: frames and units, poses and paths, timed trajectories, the race's rules, the
# vehicles' parameters and the course's drone model, commands, observations and the Controller
# interface, output files written whole and input files read within limits. Eigen only; every other
# vehsim library builds on this one.
vehsim_library(core src/geometry.cpp src/trajectory.cpp src/vehicles.cpp src/planning.cpp src/control.cpp
               src/output_file.cpp src/race_result.cpp src/input_file.cpp)
target_link_libraries(vehsim_core PUBLIC Eigen3::Eigen)
