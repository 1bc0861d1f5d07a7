add_library(wheelwear_sim_contact STATIC hertz.cc kalker.cc fastsim.cc evaluate.cc kik_piotrowski.cc exact_rolling.cc
  exact_correction.cc)
target_include_directories(wheelwear_sim_contact PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wheelwear_sim_contact PUBLIC wheelwear_sim_core)
wheelwear_project_target(wheelwear_sim_contact)
