# Bullet world from a vehsim World, race runner and recorder.
add_library(vehsim_sim src/physics_world.cpp src/drone_race.cpp src/race_io.cpp src/course_reference.cpp src/car_race.cpp)
target_include_directories(vehsim_sim PUBLIC include)
target_link_libraries(vehsim_sim PUBLIC vehsim_vehicles vehsim_planners vehsim_controllers vehsim_worlds
                      nlohmann_json::nlohmann_json PkgConfig::BULLET)
