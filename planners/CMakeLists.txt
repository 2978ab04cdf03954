# Path planning and time parameterisation (Eigen only, no physics engine).
vehsim_library(planners src/planner.cpp src/rrt_star.cpp src/any_angle.cpp src/racing_line.cpp src/speed_profile.cpp src/reeds_shepp.cpp
               src/hybrid_a_star.cpp src/line_timer.cpp src/exact_flight.cpp
               src/min_time_drive.cpp src/qss.cpp src/closed_line.cpp)
target_link_libraries(vehsim_planners PUBLIC vehsim_worlds Eigen3::Eigen PRIVATE nanoflann::nanoflann)
