# Path planning and time parameterisation (Eigen only, no physics engine).
add_library(vehsim_planners src/rrt_star.cpp src/trajectory.cpp src/reeds_shepp.cpp src/hybrid_a_star.cpp)
target_include_directories(vehsim_planners PUBLIC include)
target_link_libraries(vehsim_planners PUBLIC vehsim_worlds Eigen3::Eigen PRIVATE nanoflann::nanoflann)
