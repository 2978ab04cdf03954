# Vehicles as Bullet bodies, behind the Vehicle interface.
vehsim_library(vehicles src/drone.cpp src/car.cpp src/vehicle.cpp)
target_link_libraries(vehsim_vehicles PUBLIC vehsim_core vehsim_worlds PkgConfig::BULLET)
