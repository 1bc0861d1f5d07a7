# One INTERFACE target carries the warning flags for project code (not for generated code).
add_library(wheelwear_warnings INTERFACE)
target_compile_options(wheelwear_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Woverloaded-virtual -Wconversion -Wsign-conversion -Wdouble-promotion
  -Wformat=2 -Wimplicit-fallthrough)
# Clang checks the locking annotated with base/thread_annotations.h (GUARDED_BY, REQUIRES).
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  target_compile_options(wheelwear_warnings INTERFACE -Wthread-safety)
endif()
if(WHEELWEAR_WERROR)
  target_compile_options(wheelwear_warnings INTERFACE -Werror)
endif()

# Library code of this project: warnings on, headers found from the repository root.
function(wheelwear_project_target target)
  target_link_libraries(${target} PRIVATE wheelwear_warnings)
  target_compile_features(${target} PUBLIC cxx_std_20)
endfunction()
