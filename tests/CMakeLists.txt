# Catch2 v2 tests, one executable per module folder, one CTest test per TEST_CASE.
find_package(Catch2 2 REQUIRED)
include(Catch)

# Catch's main is slow to compile: keep it in its own object library, built once.
add_library(recoat_catch_main OBJECT catch_main.cpp)
target_link_libraries(recoat_catch_main PUBLIC Catch2::Catch2)

function(recoat_module_tests module)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(tests_${module} ${sources} $<TARGET_OBJECTS:recoat_catch_main>)
  target_link_libraries(tests_${module} PRIVATE Catch2::Catch2 ${ARGN})
  target_compile_definitions(tests_${module} PRIVATE
    RECOAT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    RECOAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  catch_discover_tests(tests_${module} PROPERTIES TIMEOUT 600)
endfunction()

recoat_module_tests(firmware_model recoat_firmware_model)
# allocation_test.cpp counts heap allocations with the project's counting operator new.
target_sources(tests_firmware_model PRIVATE $<TARGET_OBJECTS:recoat_allocation_counter>)
recoat_module_tests(msgs recoat_msgs)
# lcm-gen's decode() reads its fingerprint through a helper GCC cannot see into once inlined
# ("msg_hash may be used uninitialized"): a false positive in generated code.
target_compile_options(tests_msgs PRIVATE -Wno-maybe-uninitialized)
recoat_module_tests(bridge recoat_bridge)
recoat_module_tests(sim recoat_sim nlohmann_json::nlohmann_json)
recoat_module_tests(tools recoat_sim nlohmann_json::nlohmann_json)
# The sweep's pure logic lives beside the command (tools/recoat/sweep_*.cpp, no CLI11 there),
# with the option-text number reading it uses (read_number.cpp).
file(GLOB recoat_sweep_logic CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tools/recoat/sweep_*.cpp
     ${PROJECT_SOURCE_DIR}/tools/recoat/read_number.cpp)
if(TARGET tests_tools)
  target_sources(tests_tools PRIVATE ${recoat_sweep_logic})
  target_link_libraries(tests_tools PRIVATE MPI::MPI_CXX)  # sweep_mpi.cpp is among them
  target_link_libraries(tests_tools PRIVATE recoat_demo_printer)  # demo_printer_test.cpp
endif()

# `recoat sweep` under `mpirun -np 3` gives the table of the same sweep in child processes, and
# resumes (tests/tools/sweep_mpi_test.sh). Runs mpirun as root when the tests do (it sets
# OMPI_ALLOW_RUN_AS_ROOT*) and oversubscribes (3 ranks on 2 cores).
add_test(NAME tools.sweep_under_mpirun_matches_child_processes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/sweep_mpi_test.sh $<TARGET_FILE:recoat> ${MPIEXEC_EXECUTABLE})
set_tests_properties(tools.sweep_under_mpirun_matches_child_processes PROPERTIES TIMEOUT 300 LABELS "mpi")

# `recoat predict` keeps its JSON keys, refuses bad input with status 2, steps down to the
# fitted tier for a short deadline and is deterministic (tests/tools/predict_cli_test.sh).
add_test(NAME tools.predict_command_keeps_its_contract
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/predict_cli_test.sh $<TARGET_FILE:recoat>)
set_tests_properties(tools.predict_command_keeps_its_contract PROPERTIES TIMEOUT 300)

# `recoat calibrate --points` fits again on a calibration file's points, and its --json keeps
# its error keys (tests/tools/calibrate_cli_test.sh).
add_test(NAME tools.calibrate_command_keeps_its_contract
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/calibrate_cli_test.sh $<TARGET_FILE:recoat>
                 ${PROJECT_SOURCE_DIR}/tools/recoat/data/calibration.json)
set_tests_properties(tools.calibrate_command_keeps_its_contract PROPERTIES TIMEOUT 600)

# tools/calibration/merge_engine_seeds.py pools new engine seeds into a calibration file's points
# exactly and refuses overlapping seeds (tests/tools/merge_engine_seeds_test.py).
add_test(NAME tools.merge_engine_seeds_pools_exactly
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/merge_engine_seeds_test.py
                 ${PROJECT_SOURCE_DIR}/tools/recoat/data/calibration.json)

# tools/calibration/engine_profile.py: the mean shape of the engine's profile along the bed
# (tests/tools/engine_profile_test.py).
add_test(NAME tools.engine_profile_pools_shapes
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/engine_profile_test.py)

# tools/calibration/bed_depth_profile.py: the engine's bed as solid fraction along z, clumps
# counted at their own volume (tests/tools/bed_depth_profile_test.py).
add_test(NAME tools.bed_depth_profile_counts_exact_slab_volumes
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/bed_depth_profile_test.py)

# The bridge across processes over udpm:// in a private network namespace, with the real
# lcm-logger and lcm-logplayer (tests/bridge/udpm_test.sh); and SIGKILL at 20 random moments
# (tests/bridge/sigkill_test.sh) on the demo job's log, written at build time.
add_test(NAME bridge.udpm_across_processes_with_lcm_logger_and_logplayer
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bridge/udpm_test.sh $<TARGET_FILE:recoat>)
set_tests_properties(bridge.udpm_across_processes_with_lcm_logger_and_logplayer PROPERTIES TIMEOUT 300)
add_test(NAME bridge.sigkill_at_random_moments_loses_no_committed_layer
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bridge/sigkill_test.sh $<TARGET_FILE:recoat> ${RECOAT_DEMO_LOG})
set_tests_properties(bridge.sigkill_at_random_moments_loses_no_committed_layer PROPERTIES TIMEOUT 600)

# `recoat replay` and `recoat report` keep their contract on the demo log: JSON keys, every layer
# at window_dem, resume, truncated/garbage/missing logs, an unwritable log (tests/tools/replay_cli_test.sh).
add_test(NAME tools.replay_command_keeps_its_contract
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/replay_cli_test.sh $<TARGET_FILE:recoat> ${RECOAT_DEMO_LOG})
set_tests_properties(tools.replay_command_keeps_its_contract PROPERTIES TIMEOUT 300)
