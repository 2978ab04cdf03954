add_executable(vehsim vehsim.cpp)
target_link_libraries(vehsim PRIVATE vehsim_sim vehsim_race_snapshot CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(vehsim PRIVATE VEHSIM_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds/dd2438"
                                          VEHSIM_HEIGHTFIELD_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds/heightfield")
install(TARGETS vehsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
find_package(Threads REQUIRED)
target_link_libraries(vehsim PRIVATE Threads::Threads)
