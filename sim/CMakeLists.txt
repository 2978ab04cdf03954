# Bullet world from a vehsim World, the step loop, the Racer interface and its registry, plugins,
# result files, lap-time baselines. Names no racer: the built-in ones are in racers/.
vehsim_library(sim src/physics_world.cpp src/simulation.cpp src/racer.cpp src/options.cpp
               src/plugin.cpp src/race_io.cpp src/baseline.cpp src/bound.cpp)
target_link_libraries(vehsim_sim PUBLIC vehsim_vehicles vehsim_worlds vehsim_core
                      PkgConfig::BULLET PRIVATE nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
