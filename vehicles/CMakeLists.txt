# Vehicles as Bullet bodies.
add_library(vehsim_vehicles src/drone.cpp src/car.cpp)
target_include_directories(vehsim_vehicles PUBLIC include)
target_link_libraries(vehsim_vehicles PUBLIC vehsim_controllers PkgConfig::BULLET)
