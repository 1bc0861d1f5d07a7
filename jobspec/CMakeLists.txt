# wheelwear_jobspec: the API's JobSpec (and the JSON case file) to a simulation case. Joins the
# proto messages and the physics, for the CLI's local runs and for the daemon.
add_library(wheelwear_jobspec STATIC jobspec.cc wheelset_contact.cc)
target_include_directories(wheelwear_jobspec PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wheelwear_jobspec PUBLIC wheelwear_proto wheelwear_sim)
wheelwear_project_target(wheelwear_jobspec)
