# wheelwear_storage: the SQLite database of the daemon. Knows the proto messages, not the physics.
add_library(wheelwear_storage STATIC database.cc event_writer.cc schema.cc statement.cc stores.cc)
target_include_directories(wheelwear_storage PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wheelwear_storage PUBLIC SQLite::SQLite3 Threads::Threads wheelwear_proto)
wheelwear_project_target(wheelwear_storage)
