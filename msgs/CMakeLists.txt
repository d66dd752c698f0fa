# LCM message types, generated at build time by lcm-gen (LCM 1.3.1 ships no CMake helpers, so
# the generator runs from a custom command; TOOLCHAIN.md). C++ headers for the bridge and the
# tests; Python modules beside them for scripts and for inspecting traffic.
find_program(LCM_GEN lcm-gen REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)

file(GLOB recoat_lcm_types CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
set(recoat_msgs_cpp_dir ${CMAKE_CURRENT_BINARY_DIR}/cpp)
set(recoat_msgs_py_dir ${CMAKE_CURRENT_BINARY_DIR}/python)
set(recoat_msgs_headers "")
foreach(type_file ${recoat_lcm_types})
  get_filename_component(type_name ${type_file} NAME_WE)
  list(APPEND recoat_msgs_headers ${recoat_msgs_cpp_dir}/recoat_msgs/${type_name}.hpp)
endforeach()
add_custom_command(
  OUTPUT ${recoat_msgs_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${recoat_msgs_cpp_dir} ${recoat_msgs_py_dir}
  COMMAND ${LCM_GEN} --cpp --cpp-hpath ${recoat_msgs_cpp_dir} ${recoat_lcm_types}
  COMMAND ${LCM_GEN} --python --ppath ${recoat_msgs_py_dir} ${recoat_lcm_types}
  DEPENDS ${recoat_lcm_types}
  COMMENT "lcm-gen: C++ and Python for the recoat LCM types"
  VERBATIM)
add_custom_target(recoat_msgs_generate DEPENDS ${recoat_msgs_headers})

add_library(recoat_msgs INTERFACE)
add_dependencies(recoat_msgs recoat_msgs_generate)
# SYSTEM: the generated code is lcm-gen's, not ours to warn about.
target_include_directories(recoat_msgs SYSTEM INTERFACE ${recoat_msgs_cpp_dir})
target_link_libraries(recoat_msgs INTERFACE PkgConfig::LCM)
