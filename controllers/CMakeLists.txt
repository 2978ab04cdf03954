# PID and tracking controllers, and the course's vehicle update laws (no physics engine).
add_library(vehsim_controllers src/drone.cpp src/car.cpp)
target_include_directories(vehsim_controllers PUBLIC include)
target_link_libraries(vehsim_controllers PUBLIC vehsim_planners Eigen3::Eigen)
