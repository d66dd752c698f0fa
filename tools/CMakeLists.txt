# The `recoat` command line: one binary, a file per subcommand under tools/recoat/.
file(GLOB recoat_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/recoat/*.cpp)
# The counting operator new (tools/allocation_counter/): in `recoat` for its benchmark and in the
# firmware tests, one copy of the code.
add_library(recoat_allocation_counter OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/allocation_counter/allocation_counter.cpp)
target_include_directories(recoat_allocation_counter PUBLIC ${PROJECT_SOURCE_DIR})
# The demo printer's job and its publishing (tools/demo_printer/): `recoat demo-printer` and the tests.
add_subdirectory(demo_printer)
add_executable(recoat ${recoat_cli_sources} $<TARGET_OBJECTS:recoat_allocation_counter>)
target_link_libraries(recoat PRIVATE recoat_sim recoat_bridge recoat_demo_printer nlohmann_json::nlohmann_json CLI11::CLI11
                      MPI::MPI_CXX)  # sweep_mpi.cpp: `recoat sweep` under mpirun; sim stays free of MPI
# The shipped calibration (tools/recoat/data/calibration.json) is read from the source tree.
target_compile_definitions(recoat PRIVATE RECOAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The demo job's LCM log (issue 6, "Replay and demo"), written by every build: `recoat
# demo-printer --write-log` gives the file lcm-logger would have recorded at real pace, without
# waiting. A fixed start (2026-01-01T00:00:00Z) makes the bytes the same on every build.
# RECOAT_DEMO_LOG tells the tests (tests/CMakeLists.txt) and the README's replay where it is.
set(RECOAT_DEMO_LOG ${CMAKE_BINARY_DIR}/demo/demo_job.lcmlog CACHE INTERNAL
    "the demo job's LCM log, written at build time by recoat demo-printer")
add_custom_command(
  OUTPUT ${RECOAT_DEMO_LOG}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/demo
  COMMAND $<TARGET_FILE:recoat> demo-printer --write-log ${RECOAT_DEMO_LOG} --start-utime 1767225600000000
  DEPENDS recoat
  COMMENT "recoat demo-printer: the demo job's LCM log"
  VERBATIM)
add_custom_target(recoat_demo_log ALL DEPENDS ${RECOAT_DEMO_LOG})

# The effects benchmark's two programs (`recoat bench --effects` runs both, found beside
# `recoat`): the reference spreading case linked against the engine as built
# (recoat-effects-case) and against the engine built without cohesion and drag
# (recoat-effects-baseline, sim/CMakeLists.txt). The same main, so both time the same work.
foreach(variant case baseline)
  set(sim_library recoat_sim)
  if(variant STREQUAL "baseline")
    set(sim_library recoat_sim_baseline)
  endif()
  add_executable(recoat-effects-${variant} ${CMAKE_CURRENT_SOURCE_DIR}/effects_bench/main.cpp
                 ${CMAKE_CURRENT_SOURCE_DIR}/recoat/effects_bench_case.cpp)
  target_link_libraries(recoat-effects-${variant} PRIVATE ${sim_library} nlohmann_json::nlohmann_json)
endforeach()
