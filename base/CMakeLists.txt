# wheelwear_base: small POSIX helpers every layer may use (running a command with its output, locking a file).
add_library(wheelwear_base STATIC cores.cc file_lock.cc read_file.cc subprocess.cc)
target_include_directories(wheelwear_base PUBLIC ${PROJECT_SOURCE_DIR})
wheelwear_project_target(wheelwear_base)
