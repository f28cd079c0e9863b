# The `rosemotion` command line: argument parsing and printing over the engine.
file(GLOB ROSEMOTION_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(rosemotion ${ROSEMOTION_CLI_SOURCES})
target_include_directories(rosemotion PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rosemotion PRIVATE rosemotion_engine rosemotion_report rosemotion_render rosemotion_capture rosemotion_bench rosemotion_editor CLI11::CLI11 rosemotion_warnings)
target_compile_definitions(rosemotion PRIVATE ROSEMOTION_VERSION="${PROJECT_VERSION}"
  ROSEMOTION_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(rosemotion PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Assets next to the executable, so an installed or copied build finds them.
file(GLOB ROSEMOTION_ASSET_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/assets/*)
add_custom_command(TARGET rosemotion POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/assets
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${ROSEMOTION_ASSET_FILES} ${CMAKE_BINARY_DIR}/assets/)
