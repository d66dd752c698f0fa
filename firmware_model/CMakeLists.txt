# The embedded layer: header-only contact laws shared with sim/, the Predictor interface and the
# real-time reduced-order core (window DEM, fidelity ladder, calibration fit). Eigen and the
# standard library only (../shared/design/ARCHITECTURE.md).
add_library(recoat_firmware_model STATIC
  predictor.cpp
  calibration.cpp
  window_dem.cpp
  realtime_predictor.cpp
  calibration_fit.cpp)
target_include_directories(recoat_firmware_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(recoat_firmware_model PUBLIC Eigen3::Eigen)
