# wheelwear_storage: the SQLite database of the daemon. Knows the proto messages, not the physics.
# zlib deflates the stored profile snapshots and histories (codec.h): Debian's, already a
# dependency of gRPC, and fast enough to keep pace with the writer.
add_library(wheelwear_storage STATIC codec.cc database.cc event_log.cc event_writer.cc schema.cc
  statement.cc stores.cc)
target_include_directories(wheelwear_storage PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wheelwear_storage PUBLIC SQLite::SQLite3 ZLIB::ZLIB Threads::Threads wheelwear_proto)
wheelwear_project_target(wheelwear_storage)
