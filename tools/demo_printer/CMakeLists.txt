# The demo printer (issue 6): the demo job as data and its publishing over LCM or into an LCM
# log file. A static library for `recoat demo-printer` and the tests (tests/tools/).
add_library(recoat_demo_printer STATIC ${CMAKE_CURRENT_SOURCE_DIR}/demo_job.cpp
            ${CMAKE_CURRENT_SOURCE_DIR}/demo_printer.cpp)
target_include_directories(recoat_demo_printer PUBLIC ${PROJECT_SOURCE_DIR})
# recoat_bridge: the channel names and the job-id rule, so the printer sends what the bridge takes.
target_link_libraries(recoat_demo_printer PUBLIC recoat_msgs recoat_bridge)
