# ctest layers.views_hold: every layer's view (cmake/Layers.cmake) lets its sources include the
# public headers of the layers it USES and no other layer's, public or private. For each layer,
# a one-line source including a header of a layer it may not use must fail to compile with the
# layer's include paths, and one including a header of each layer it uses must find it.
#   cmake -DCXX=... -DLAYERS_DIR=build/layers -DSOURCE_DIR=. -DLAYERS="core;io;..." -P check_layers.cmake
cmake_minimum_required(VERSION 3.25)
set(failures "")
set(scratch ${LAYERS_DIR}/check)
file(MAKE_DIRECTORY ${scratch})
foreach(layer IN LISTS LAYERS)
  file(READ ${LAYERS_DIR}/${layer}/uses.txt uses)
  foreach(other IN LISTS LAYERS)
    # a public header of the other layer, and a private one where it has any
    file(GLOB public RELATIVE ${SOURCE_DIR}/include ${SOURCE_DIR}/include/saferl/${other}/*.hpp)
    file(GLOB_RECURSE private RELATIVE ${SOURCE_DIR}/src ${SOURCE_DIR}/src/${other}/*.hpp)
    set(headers "")
    if(public)
      list(GET public 0 header)
      list(APPEND headers ${header})
    endif()
    if(private AND NOT other STREQUAL layer)
      list(GET private 0 header)
      list(APPEND headers ${header})
    endif()
    foreach(header IN LISTS headers)
      set(allowed FALSE)
      if(other STREQUAL layer OR (other IN_LIST uses AND header MATCHES "^saferl/"))
        set(allowed TRUE)
      endif()
      file(WRITE ${scratch}/probe.cpp "#include \"${header}\"\n")
      # -E -MG: resolve the include only (a missing header is listed, not an error, so the probe
      # needs none of the packages the header itself includes); the path it resolved to says
      # whether the view holds the header
      execute_process(COMMAND ${CXX} -E -M -MG -I ${LAYERS_DIR}/${layer}/public -I ${LAYERS_DIR}/${layer}/private
                              ${scratch}/probe.cpp
                      OUTPUT_VARIABLE deps ERROR_VARIABLE errors RESULT_VARIABLE rc)
      string(REPLACE "\\\n" " " deps "${deps}")
      set(found FALSE)
      if(rc EQUAL 0 AND deps MATCHES "${LAYERS_DIR}/${layer}/(public|private)/${header}")
        set(found TRUE)
      endif()
      if(allowed AND NOT found)
        string(APPEND failures "  ${layer} may use ${header} and cannot include it (${errors})\n")
      elseif(NOT allowed AND found)
        string(APPEND failures "  ${layer} includes ${header}, which its layer may not use\n")
      endif()
    endforeach()
  endforeach()
endforeach()
if(failures)
  message(FATAL_ERROR "the layers' views do not hold:\n${failures}")
endif()
list(LENGTH LAYERS n)
message(STATUS "${n} layers: each sees only the layers it uses")
