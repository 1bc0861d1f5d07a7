cmake_minimum_required(VERSION 3.25)
project(wheelwear VERSION 0.1.0 DESCRIPTION "Railway wheel wear prediction service" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(WHEELWEAR_BUILD_TESTS "Build the test suites" ON)
option(WHEELWEAR_BUILD_BENCH "Build the benchmarks in bench/" OFF)
option(WHEELWEAR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WHEELWEAR_TSAN "Build with ThreadSanitizer" OFF)
# Clang only: everything compiled with libFuzzer's coverage, ASan and UBSan, and fuzz/'s targets
# linked with libFuzzer (scripts/test.sh --fuzz builds and runs those alone).
option(WHEELWEAR_FUZZ "Build the fuzz targets with libFuzzer" OFF)
# OFF by default: a compiler's false positive must never stop a user's build; the test script
# and CI turn it on.
option(WHEELWEAR_WERROR "Treat warnings in project code as errors" OFF)
# The Python client (client/python) is left out with a warning when its tools are missing,
# unless this asks for it (the test script does).
option(WHEELWEAR_REQUIRE_PYTHON "Fail the configuration if the Python client cannot be built" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(spdlog REQUIRED)

include(cmake/Warnings.cmake)
if(WHEELWEAR_BUILD_TESTS)
  enable_testing()  # before the folders: client/python adds its tests where it is
endif()

configure_file(cmake/version.h.in ${CMAKE_BINARY_DIR}/generated/wheelwear/version.h @ONLY)
add_library(wheelwear_version INTERFACE)
target_include_directories(wheelwear_version INTERFACE ${CMAKE_BINARY_DIR}/generated)

# Sanitizers apply to everything we compile, so that the instrumented test binaries link.
if(WHEELWEAR_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(WHEELWEAR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(WHEELWEAR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "WHEELWEAR_FUZZ needs Clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# The layers, lowest first; each folder holds one library target and depends only on those above it.
add_subdirectory(base)      # wheelwear_base: POSIX helpers (running a command)
add_subdirectory(proto)     # wheelwear_proto: the only target with generated code
add_subdirectory(sim)       # wheelwear_sim: physics, Eigen only
add_subdirectory(storage)   # wheelwear_storage: SQLite, knows proto messages
add_subdirectory(api)       # wheelwear_api: the API messages to and from the physics
add_subdirectory(server)    # wheelwear_server + wheelweard
add_subdirectory(client)    # wheelwear_client + wheelwear
add_subdirectory(fuzz)      # a fuzz target per parser of outside input (no library)

if(WHEELWEAR_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(WHEELWEAR_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
