# The direction of dependencies, folder by folder: base <- sim <- api <- storage, server,
# client, and proto (the API) <- api, storage, server, client; sim/ includes no service
# layer, storage/ no gRPC, server/ and client/ not each other, client/ not sim/ (only api/).
set(bad "")
set(include "^[ \t]*#[ \t]*include[ \t]*[<\"]")

# Every file under `folder` including a header that matches `forbidden` is a violation, except
# the files named after it (relative to the folder).
function(forbid folder forbidden)
  file(GLOB_RECURSE files ${ROOT}/${folder}/*.h ${ROOT}/${folder}/*.cc)
  foreach(allowed ${ARGN})
    list(REMOVE_ITEM files ${ROOT}/${folder}/${allowed})
  endforeach()
  foreach(f ${files})
    file(STRINGS ${f} lines REGEX "${include}(${forbidden})")
    if(lines)
      list(APPEND bad "${f}: ${lines}")
    endif()
  endforeach()
  set(bad "${bad}" PARENT_SCOPE)
endfunction()

# base/ is below everything.
forbid(base "sim/|api/|storage/|server/|client/")
# The API's own code (the enums' names beside the generated messages) knows only the messages.
forbid(proto "base/|sim/|api/|storage/|server/|client/")
# The physics knows nothing of the API, storage or the service.
forbid(sim "grpc|grpcpp|google/protobuf|sqlite3|wheelwear/v1|api/|storage/|server/|client/")
# api/ (the API's conversions to the physics) knows neither the service nor the CLI.
forbid(api "storage/|server/|client/")
forbid(storage "grpc|grpcpp|server/|client/")
# The daemon and the CLI are siblings; the CLI reaches storage only through the daemon.
forbid(server "client/")
forbid(client "server/|storage/")
# The CLI reaches the physics only through api/, in the API's messages.
forbid(client "sim/")
# The fuzz targets reach the parsers where the daemon and the CLI reach them, not through the CLI.
forbid(fuzz "client/")

if(bad)
  string(REPLACE ";" "\n" bad "${bad}")
  message(FATAL_ERROR "layering violated:\n${bad}")
endif()
file(GLOB_RECURSE sim_files ${ROOT}/sim/*.h ${ROOT}/sim/*.cc)
list(LENGTH sim_files n)
message(STATUS "layering ok: ${n} files under sim/")
