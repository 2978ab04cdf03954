# Map data, file formats and geometry queries. No physics engine.
vehsim_library(worlds src/world.cpp src/clearance.cpp src/free_space_grid.cpp src/course_reference.cpp
               src/race_checks.cpp src/heightfield_io.cpp src/ground.cpp src/region.cpp
               src/movingai_scenarios.cpp src/shortest_disc_path.cpp src/ros_map.cpp src/track.cpp src/chassis.cpp)
target_link_libraries(vehsim_worlds PUBLIC vehsim_core Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json PNG::PNG yaml-cpp netpbm)
