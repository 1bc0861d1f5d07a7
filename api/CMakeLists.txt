# wheelwear_api: the one layer between the API's messages and the physics (the JobSpec and the
# JSON case file to a simulation case, results back to messages), for the CLI and the daemon.
add_library(wheelwear_api STATIC contact.cc engine.cc jobspec.cc outputs.cc profiles.cc wheelset_contact.cc)
target_include_directories(wheelwear_api PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wheelwear_api PUBLIC wheelwear_proto wheelwear_sim PRIVATE wheelwear_base)
wheelwear_project_target(wheelwear_api)
