# Map data, file formats and geometry queries. No physics engine.
add_library(vehsim_worlds src/world.cpp src/clearance.cpp src/free_space_grid.cpp)
target_include_directories(vehsim_worlds PUBLIC include)
target_link_libraries(vehsim_worlds PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
