# The built-in racers: the drone (informed RRT*, racing line, minimum-time flight, PD tracking) and
# the car (Hybrid A*, faired racing line, traction-limited profile, pure pursuit), each verified in
# the simulator before the release. Racers are a layer above sim: sim never names them.
vehsim_library(racers src/builtin.cpp src/params.cpp src/drone_racer.cpp src/car_racer.cpp)
target_link_libraries(vehsim_racers PUBLIC vehsim_sim vehsim_planners vehsim_controllers)
