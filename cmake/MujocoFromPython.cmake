# MuJoCo from the Python package `mujoco` rather than the system: its wheels ship MuJoCo's shared
# library (libmujoco.so.VERSION, next to the bindings) and headers (include/mujoco), so the Python
# module builds wherever pip can fetch that package (pyproject.toml asks for the same version at
# build time and at run time: the library's file name carries it). Defines mujoco::mujoco, as
# find_package(mujoco) does.
find_package(Python 3.8 REQUIRED COMPONENTS Interpreter)
execute_process(
  COMMAND "${Python_EXECUTABLE}" -c "import mujoco, os; print(os.path.dirname(mujoco.__file__)); print(mujoco.__version__)"
  OUTPUT_VARIABLE _saferl_mujoco RESULT_VARIABLE _saferl_mujoco_rc ERROR_VARIABLE _saferl_mujoco_error
  OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT _saferl_mujoco_rc EQUAL 0)
  message(FATAL_ERROR "SAFERL_MUJOCO_FROM_PYTHON: ${Python_EXECUTABLE} cannot import mujoco "
                      "(pip install mujoco, or turn the option off to use the system's MuJoCo):\n${_saferl_mujoco_error}")
endif()
string(REPLACE "\n" ";" _saferl_mujoco "${_saferl_mujoco}")
list(GET _saferl_mujoco 0 SAFERL_MUJOCO_PYTHON_DIR)
list(GET _saferl_mujoco 1 _saferl_mujoco_version)
set(_saferl_mujoco_library "${SAFERL_MUJOCO_PYTHON_DIR}/libmujoco.so.${_saferl_mujoco_version}")
if(NOT EXISTS "${_saferl_mujoco_library}" OR NOT EXISTS "${SAFERL_MUJOCO_PYTHON_DIR}/include/mujoco/mujoco.h")
  message(FATAL_ERROR "SAFERL_MUJOCO_FROM_PYTHON: the mujoco package at ${SAFERL_MUJOCO_PYTHON_DIR} has no "
                      "libmujoco.so.${_saferl_mujoco_version} or include/mujoco/mujoco.h")
endif()
add_library(mujoco::mujoco SHARED IMPORTED)
set_target_properties(mujoco::mujoco PROPERTIES
  IMPORTED_LOCATION "${_saferl_mujoco_library}"
  IMPORTED_SONAME "libmujoco.so.${_saferl_mujoco_version}"
  INTERFACE_INCLUDE_DIRECTORIES "${SAFERL_MUJOCO_PYTHON_DIR}/include")
message(STATUS "saferl: MuJoCo ${_saferl_mujoco_version} from the Python package at ${SAFERL_MUJOCO_PYTHON_DIR}")
