# Examples built against an installed vehsim, as a user's own project would be:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/path/to/vehsim/prefix
#   cmake --build build-examples
cmake_minimum_required(VERSION 3.20)
project(vehsim_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# As vehsim itself: no fused multiply-add, so lap times do not depend on the optimiser.
add_compile_options(-Wall -Wextra -ffp-contract=off)

find_package(vehsim 0.2 REQUIRED)

# A plugin: `vehsim racers --plugin build-examples/libexample_racers.so` lists its racers.
add_library(example_racers MODULE racers_plugin.cpp)
target_link_libraries(example_racers PRIVATE vehsim::vehsim)

# A program of its own that runs the race loop itself with the step API.
add_executable(step_loop step_loop.cpp)
target_link_libraries(step_loop PRIVATE vehsim::vehsim)
