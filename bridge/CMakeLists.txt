# The shadow-mode bridge (bridge/README.md): a static library that `recoat bridge`, `recoat
# replay` and the tests link. It sees the model only through firmware_model's Predictor.
find_package(SQLite3 REQUIRED)            # the log (job_log.cpp)
find_package(Boost 1.74 REQUIRED)         # Asio, header-only (lcm_asio.cpp)
file(GLOB recoat_bridge_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(recoat_bridge STATIC ${recoat_bridge_sources})
target_include_directories(recoat_bridge PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(recoat_bridge PUBLIC recoat_firmware_model recoat_msgs Threads::Threads
                      PRIVATE SQLite::SQLite3 Boost::headers)
