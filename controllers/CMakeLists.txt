# PID and tracking controllers behind the Controller interface (no physics engine).
vehsim_library(controllers src/drone.cpp src/car.cpp)
target_link_libraries(vehsim_controllers PUBLIC vehsim_core Eigen3::Eigen)
