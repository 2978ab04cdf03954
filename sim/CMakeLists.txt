# Bullet world from a vehsim World, the step loop, racers and their registry, plugins, result files,
# lap-time baselines.
vehsim_library(sim src/physics_world.cpp src/simulation.cpp src/racer.cpp src/drone_racer.cpp src/car_racer.cpp
               src/plugin.cpp src/race_io.cpp src/baseline.cpp src/sweep.cpp)
target_link_libraries(vehsim_sim PUBLIC vehsim_vehicles vehsim_planners vehsim_controllers vehsim_worlds vehsim_core
                      PkgConfig::BULLET PRIVATE nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
