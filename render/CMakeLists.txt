# Off-screen snapshots (OSMesa) and PNG files. Needs a world and a trajectory, nothing else.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(PNG REQUIRED)
add_library(vehsim_render src/snapshot.cpp)
target_include_directories(vehsim_render PUBLIC include)
target_link_libraries(vehsim_render PUBLIC vehsim_worlds PRIVATE PkgConfig::OSMESA PNG::PNG)

# Scenes from race results, for the command line, tests and benchmarks.
add_library(vehsim_race_snapshot src/race_snapshot.cpp)
target_link_libraries(vehsim_race_snapshot PUBLIC vehsim_render vehsim_sim)
