# The library's layers (docs/architecture.md). Each layer is an object library that sees only
# the public headers of the layers it may use and its own private headers in src/LAYER, through
# a directory of symbolic links made here (build/layers/LAYER): an include of a layer it may not
# use fails to compile. The objects are linked into the one library a consumer sees (saferl).
#
#   saferl_layer(NAME name SOURCES ... USES layer... [HEADERS top-level.hpp...] [LIBRARIES ...])
#
# USES lists every layer whose headers the layer includes, directly or through another layer's
# headers (so the whole closure below it); HEADERS the top-level headers (include/saferl/*.hpp)
# it includes; LIBRARIES the packages it compiles against.
function(saferl_layer)
  cmake_parse_arguments(L "" "NAME" "SOURCES;USES;HEADERS;LIBRARIES" ${ARGN})
  set(view ${CMAKE_CURRENT_BINARY_DIR}/layers/${L_NAME})
  file(REMOVE_RECURSE ${view})
  file(MAKE_DIRECTORY ${view}/public/saferl ${view}/private)
  foreach(layer IN LISTS L_NAME L_USES)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include/saferl/${layer})
      file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/include/saferl/${layer} ${view}/public/saferl/${layer} SYMBOLIC)
    endif()
  endforeach()
  foreach(header IN LISTS L_HEADERS)
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/include/saferl/${header} ${view}/public/saferl/${header} SYMBOLIC)
  endforeach()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${L_NAME})
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/src/${L_NAME} ${view}/private/${L_NAME} SYMBOLIC)
  endif()
  # what the layer may use, for the test that the views hold (tests/check_layers.cmake)
  file(WRITE ${view}/uses.txt "${L_USES}")
  add_library(saferl_layer_${L_NAME} OBJECT ${L_SOURCES})
  target_include_directories(saferl_layer_${L_NAME} PRIVATE ${view}/public ${view}/private)
  target_link_libraries(saferl_layer_${L_NAME} PRIVATE Eigen3::Eigen ${L_LIBRARIES} saferl_warnings)
  target_compile_features(saferl_layer_${L_NAME} PRIVATE cxx_std_20)
  if(SAFERL_NATIVE)
    target_compile_options(saferl_layer_${L_NAME} PRIVATE -march=native)
  endif()
endfunction()
