# Off-screen snapshots and PNG files, and videos encoded with FFmpeg's libraries (libavcodec,
# libavformat, libswscale). Needs a world and a trajectory, nothing else.
#
# Backend: OSMesa (Debian 12's libosmesa6-dev) by default, or EGL on Mesa's surfaceless platform
# (libegl-dev), which replaces it where Mesa no longer ships OSMesa (Mesa >= 25.1). Both render
# with llvmpipe and need no display or GPU.
set(VEHSIM_RENDER_BACKEND "auto" CACHE STRING "Off-screen OpenGL backend: auto, osmesa or egl")
set_property(CACHE VEHSIM_RENDER_BACKEND PROPERTY STRINGS auto osmesa egl)
pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
pkg_check_modules(EGL IMPORTED_TARGET egl)
pkg_check_modules(GL IMPORTED_TARGET gl)
find_package(PNG REQUIRED)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libswscale libavutil)
vehsim_library(render src/snapshot.cpp src/offscreen_context.cpp src/png_io.cpp src/replay.cpp src/chart.cpp
               src/race_snapshot.cpp src/video.cpp src/video_encoder.cpp src/ghost.cpp)
target_link_libraries(vehsim_render PUBLIC vehsim_worlds PRIVATE PNG::PNG nlohmann_json::nlohmann_json
                                                                 PkgConfig::FFMPEG)
if(NOT VEHSIM_RENDER_BACKEND STREQUAL "egl" AND OSMESA_FOUND)
  target_link_libraries(vehsim_render PRIVATE PkgConfig::OSMESA)
  target_compile_definitions(vehsim_render PRIVATE VEHSIM_RENDER_OSMESA)
  message(STATUS "vehsim: snapshots render with OSMesa")
elseif(NOT VEHSIM_RENDER_BACKEND STREQUAL "osmesa" AND EGL_FOUND AND GL_FOUND)
  target_link_libraries(vehsim_render PRIVATE PkgConfig::EGL PkgConfig::GL)
  target_compile_definitions(vehsim_render PRIVATE VEHSIM_RENDER_EGL)
  message(STATUS "vehsim: snapshots render with EGL (surfaceless)")
else()
  message(FATAL_ERROR "vehsim: no off-screen OpenGL backend for VEHSIM_RENDER_BACKEND=${VEHSIM_RENDER_BACKEND}: "
                      "install libosmesa6-dev (OSMesa) or libegl-dev (EGL), see .ci/install-deps")
endif()

