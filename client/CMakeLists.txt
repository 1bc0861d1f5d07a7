# wheelwear_client: talking to the daemon and the command implementations; wheelwear: the CLI.
add_library(wheelwear_client STATIC
  cli.cc connection.cc server_commands.cc contact_command.cc contact_output.cc svg_plot.cc
  geometry_commands.cc run_command.cc run_outputs.cc call.cc job_commands.cc sweep_commands.cc summary.cc
  wheelset_contact_command.cc)
target_include_directories(wheelwear_client PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wheelwear_client
  PUBLIC wheelwear_proto wheelwear_sim wheelwear_api wheelwear_version CLI11::CLI11
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE wheelwear_base)
wheelwear_project_target(wheelwear_client)

add_executable(wheelwear main.cc)
target_link_libraries(wheelwear PRIVATE wheelwear_client)
wheelwear_project_target(wheelwear)
install(TARGETS wheelwear RUNTIME DESTINATION bin)

add_subdirectory(python)  # the Python client's generated modules and its tests
