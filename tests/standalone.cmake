# Fails when a file of the repository refers to the folder beside it that the project's own
# machines happen to have and a user's clone does not: the tests' data live in tests/data.
set(outside "../sha")
string(APPEND outside "red")  # spelt in two pieces so that this file does not match itself
file(GLOB_RECURSE files LIST_DIRECTORIES false RELATIVE ${ROOT}
  ${ROOT}/*.cc ${ROOT}/*.h ${ROOT}/*.cmake ${ROOT}/*CMakeLists.txt ${ROOT}/*.sh ${ROOT}/*.md
  ${ROOT}/*.py ${ROOT}/*.json ${ROOT}/*.proto ${ROOT}/.ci/*)
set(bad "")
set(checked 0)
foreach(f ${files})
  if(f MATCHES "^(build|\\.git/|var/)")
    continue()
  endif()
  math(EXPR checked "${checked} + 1")
  file(READ ${ROOT}/${f} text)
  string(FIND "${text}" "${outside}" at)
  if(NOT at EQUAL -1)
    list(APPEND bad ${f})
  endif()
endforeach()
if(bad)
  string(REPLACE ";" "\n  " bad "${bad}")
  message(FATAL_ERROR "these files refer to ${outside}, which a clone does not have:\n  ${bad}")
endif()
message(STATUS "standalone: ${checked} files, none refers outside the repository")
