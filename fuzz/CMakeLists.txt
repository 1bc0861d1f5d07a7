# Fuzz targets for every parser of outside input (issue 22, item 9), one LLVMFuzzerTestOneInput
# each. With WHEELWEAR_FUZZ (Clang only: scripts/test.sh --fuzz) they are libFuzzer binaries and
# ctest explores each for WHEELWEAR_FUZZ_SECONDS from its seed corpus (label "fuzz"); otherwise
# replay_main.cc runs each once over its seed corpus and its regression inputs, so every build
# (GCC, ASan, Clang) checks those (label "unit").
set(WHEELWEAR_FUZZ_SECONDS 20 CACHE STRING "seconds ctest fuzzes each target (WHEELWEAR_FUZZ)")

# target -> the library it needs, and the longest input worth trying.
set(fuzz_targets
  "case_json:wheelwear_api:4096"
  "submit_request:wheelwear_server:4096"
  "sweep_request:wheelwear_server:4096"
  "route_json:wheelwear_api:4096"
  "measured_track:wheelwear_sim:4096"
  "profile_file:wheelwear_sim:20000"
  "stored_blobs:wheelwear_storage:20000"
  "wheelset_contact_request:wheelwear_api:4096")

add_custom_target(fuzz_all)
foreach(entry ${fuzz_targets})
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 lib)
  list(GET parts 2 max_len)
  set(target fuzz_${name})
  if(WHEELWEAR_FUZZ)
    add_executable(${target} fuzz_${name}.cc)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${target} fuzz_${name}.cc replay_main.cc)
  endif()
  target_link_libraries(${target} PRIVATE ${lib})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  wheelwear_project_target(${target})
  add_dependencies(fuzz_all ${target})

  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  set(inputs ${corpus})
  if(EXISTS ${regressions})
    list(APPEND inputs ${regressions})
  endif()
  if(WHEELWEAR_BUILD_TESTS)
    if(WHEELWEAR_FUZZ)
      # -runs=0: each input once, then exit.
      add_test(NAME fuzz.${name}.replay COMMAND ${target} -runs=0 ${inputs})
      # New inputs go to a folder of the build, never into the sources; one that fails is
      # written to the build folder as crash-*, timeout-* or oom-* (keep it in regressions/).
      set(found ${CMAKE_CURRENT_BINARY_DIR}/found/${name})
      file(MAKE_DIRECTORY ${found})
      add_test(NAME fuzz.${name}.explore
               COMMAND ${target} -max_total_time=${WHEELWEAR_FUZZ_SECONDS} -max_len=${max_len}
                       -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
                       -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/${name}- ${found} ${inputs})
      set_tests_properties(fuzz.${name}.explore PROPERTIES LABELS fuzz TIMEOUT 600)
      set_tests_properties(fuzz.${name}.replay PROPERTIES LABELS fuzz)
    else()
      add_test(NAME fuzz.${name}.replay COMMAND ${target} ${inputs})
      set_tests_properties(fuzz.${name}.replay PROPERTIES LABELS unit)
    endif()
  endif()
endforeach()
