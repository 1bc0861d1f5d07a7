# wheelwear_server: the daemon's job manager and gRPC service; wheelweard: its program.
add_library(wheelwear_server STATIC
  auth.cc daemon.cc event_hub.cc executor.cc grpc_status.cc job_events.cc job_host.cc
  job_manager.cc job_reads.cc local_executor.cc request_checks.cc service.cc
  slurm.cc slurm_executor.cc sweep_expansion.cc watch_reactor.cc worker.cc)
target_include_directories(wheelwear_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wheelwear_server
  PUBLIC wheelwear_proto wheelwear_storage wheelwear_sim wheelwear_api wheelwear_version
  PRIVATE wheelwear_base gRPC::grpc++_reflection spdlog::spdlog nlohmann_json::nlohmann_json)
wheelwear_project_target(wheelwear_server)

add_executable(wheelweard main.cc)
target_link_libraries(wheelweard PRIVATE wheelwear_server CLI11::CLI11 spdlog::spdlog)
wheelwear_project_target(wheelweard)
install(TARGETS wheelweard RUNTIME DESTINATION bin)
