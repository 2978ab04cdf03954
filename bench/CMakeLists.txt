add_executable(vehsim_bench bench_races.cpp)
target_link_libraries(vehsim_bench PRIVATE vehsim_sim vehsim_race_snapshot benchmark::benchmark)
target_compile_definitions(vehsim_bench PRIVATE VEHSIM_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds/dd2438")

