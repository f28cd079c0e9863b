# The editor (issue 11): a library the `rosemotion` executable links (the
# `edit` subcommand) and the ui tests drive headless.
# Depends on the renderer, the ImGui backends of third_party/imgui and the
# engine's readers (formats/input.hpp); the engine's editable take will
# replace today's loading (motion_source.hpp is the seam).
file(GLOB ROSEMOTION_EDITOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rosemotion_editor STATIC ${ROSEMOTION_EDITOR_SOURCES})
# Headers as "editor/...". The CLI's folder for commands.hpp (edit_command.hpp
# is included by the CLI only).
target_include_directories(rosemotion_editor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/.. PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../cli)
target_link_libraries(rosemotion_editor
  PUBLIC rosemotion_render rosemotion_imgui_backends rosemotion_engine rosemotion_capture CLI11::CLI11
  PRIVATE rosemotion_warnings)
target_compile_definitions(rosemotion_editor PRIVATE ROSEMOTION_SOURCE_ASSETS="${PROJECT_SOURCE_DIR}/assets"
  ROSEMOTION_VERSION="${PROJECT_VERSION}")
