cmake_minimum_required(VERSION 3.25)
project(saferl VERSION 0.1.0 DESCRIPTION "Constrained policy optimisation in C++" LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SAFERL_BUILD_TESTS "Build the unit tests" ON)
option(SAFERL_BUILD_BENCHMARKS "Build the micro-benchmarks (needs Google Benchmark)" ON)
option(SAFERL_NATIVE "Compile the library for this machine's CPU (-march=native)" ON)
option(BUILD_SHARED_LIBS "Build saferl as a shared library" OFF)
option(SAFERL_BUILD_PYTHON "Build the Python module (pip install . turns it on)" OFF)
option(SAFERL_WITH_MPI "Data-parallel training over MPI (needs an MPI implementation; on when one is found)" ON)
option(SAFERL_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)
set(SAFERL_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined or thread (empty: none)")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(SAFERL_SANITIZE)
  # every target, tests included, so that errors are caught where they happen; any UB report fails
  add_compile_options(-fsanitize=${SAFERL_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${SAFERL_SANITIZE})
endif()

if(SAFERL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SAFERL_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(mujoco REQUIRED)
find_package(yaml-cpp REQUIRED)

# the MJCF models, compiled into the library
# every algorithm is a file of its own in src/algos (its registry entry next to its update)
file(GLOB SAFERL_ALGORITHMS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/algos/*.cpp)
file(GLOB SAFERL_MODELS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/envs/models/*.xml)
set(SAFERL_EMBEDDED_MODELS ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_models.cpp)
string(REPLACE ";" "|" SAFERL_MODEL_LIST "${SAFERL_MODELS}")
add_custom_command(OUTPUT ${SAFERL_EMBEDDED_MODELS}
  COMMAND ${CMAKE_COMMAND} -DMODELS=${SAFERL_MODEL_LIST} -DOUTPUT=${SAFERL_EMBEDDED_MODELS}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_models.cmake
  DEPENDS ${SAFERL_MODELS} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_models.cmake
  COMMENT "Embedding MJCF models" VERBATIM)

include(GNUInstallDirs)

add_library(saferl
  src/core/communicator.cpp
  src/core/conjugate_gradient.cpp
  src/core/cpo_dual.cpp
  src/core/line_search.cpp
  src/nn/activation.cpp
  src/nn/mlp.cpp
  src/nn/adam.cpp
  src/nn/gaussian_policy.cpp
  src/envs/mujoco_env.cpp
  src/envs/registry.cpp
  src/envs/saute.cpp
  src/envs/cost_selection.cpp
  src/envs/velocity/velocity_env.cpp
  src/envs/velocity/half_cheetah.cpp
  src/envs/velocity/planar_walker.cpp
  src/envs/velocity/swimmer.cpp
  src/envs/velocity/ant.cpp
  src/envs/velocity/humanoid.cpp
  src/envs/navigation/safety_point_circle.cpp
  src/envs/navigation/navigation_tasks.cpp
  src/envs/paper/paper_robot.cpp
  src/envs/paper/circle.cpp
  src/envs/paper/gather.cpp
  src/rl/normalizer.cpp
  src/rl/sampler.cpp
  src/rl/advantages.cpp
  src/rl/value_function.cpp
  src/rl/failure_predictor.cpp
  ${SAFERL_ALGORITHMS}
  src/train/config.cpp
  src/train/checkpoint.cpp
  src/train/files.cpp
  src/train/experiment.cpp
  src/train/trainer.cpp
  src/train/export.cpp
  src/train/bench.cpp
  ${SAFERL_EMBEDDED_MODELS}
)
add_library(saferl::saferl ALIAS saferl)
target_include_directories(saferl PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(saferl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(saferl PUBLIC Eigen3::Eigen PRIVATE mujoco::mujoco yaml-cpp)
target_compile_features(saferl PUBLIC cxx_std_20)

add_library(saferl_warnings INTERFACE)
target_compile_options(saferl_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion
  # GCC 12 reports false "may be used uninitialized" inside its own AVX-512 intrinsics headers as
  # Eigen inlines them; nothing in our code is involved
  $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>
  # and a false -Wrestrict in its own std::string concatenation (GCC bug 105329)
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
# Eigen's inline code differs with the instruction set, and mixing objects built for different
# sets is undefined behaviour (seen: a crash when a consumer without -march=native freed a matrix
# made by the library with it). So the flag is part of the package's interface: whoever links
# saferl compiles for the same CPU.
if(SAFERL_NATIVE)
  target_compile_options(saferl PUBLIC -march=native)
endif()
target_link_libraries(saferl PRIVATE $<BUILD_INTERFACE:saferl_warnings>)

# MPI lives in its own small library, so that the core library and its consumers never need it
set(SAFERL_HAVE_MPI OFF)
if(SAFERL_WITH_MPI)
  # the C API through the C++ component (no C language needed here or in consumers; the deprecated
  # MPI C++ bindings are not used)
  set(MPI_CXX_SKIP_MPICXX ON CACHE BOOL "" FORCE)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(SAFERL_HAVE_MPI ON)
    add_library(saferl_mpi src/mpi/mpi_communicator.cpp)
    add_library(saferl::mpi ALIAS saferl_mpi)
    set_target_properties(saferl_mpi PROPERTIES EXPORT_NAME mpi)
    target_link_libraries(saferl_mpi PUBLIC saferl MPI::MPI_CXX PRIVATE $<BUILD_INTERFACE:saferl_warnings>)
    message(STATUS "saferl: MPI found: data-parallel training on")
  else()
    message(STATUS "saferl: no MPI found: single-process training only")
  endif()
endif()

find_package(CLI11 CONFIG REQUIRED)
add_executable(saferl_cli apps/saferl/main.cpp apps/saferl/demo.cpp apps/saferl/env_commands.cpp
  apps/saferl/train_commands.cpp
  apps/saferl/experiment_commands.cpp
  apps/saferl/bench_command.cpp
  apps/saferl/plugins.cpp
  apps/saferl/progress_bar.cpp)
# ENABLE_EXPORTS: plugins (saferl/plugin.hpp) resolve saferl's symbols against the executable,
# so that the environments they register join its registry
set_target_properties(saferl_cli PROPERTIES OUTPUT_NAME saferl ENABLE_EXPORTS ON)
target_link_libraries(saferl_cli PRIVATE saferl CLI11::CLI11 yaml-cpp saferl_warnings ${CMAKE_DL_LIBS})

# saferl::plugin: what a plugin builds with (the headers and Eigen; no library, see above)
add_library(saferl_plugin INTERFACE)
add_library(saferl::plugin ALIAS saferl_plugin)
set_target_properties(saferl_plugin PROPERTIES EXPORT_NAME plugin)
target_include_directories(saferl_plugin INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(saferl_plugin INTERFACE Eigen3::Eigen)
target_compile_features(saferl_plugin INTERFACE cxx_std_20)
if(SAFERL_NATIVE)
  # the instruction set is part of the interface (see saferl above): Eigen objects cross over
  target_compile_options(saferl_plugin INTERFACE -march=native)
endif()
if(SAFERL_HAVE_MPI)
  target_link_libraries(saferl_cli PRIVATE saferl_mpi)
  target_compile_definitions(saferl_cli PRIVATE SAFERL_HAVE_MPI=1)
endif()

if(SAFERL_BUILD_PYTHON)
  find_package(Python 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(_saferl python/saferl_module.cpp)
  target_link_libraries(_saferl PRIVATE saferl)
  install(TARGETS _saferl LIBRARY DESTINATION saferl COMPONENT python)
endif()

if(SAFERL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SAFERL_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(SAFERL_FUZZ)
  add_subdirectory(fuzz)
endif()

# installation: headers, library, CLI and a relocatable CMake package
include(CMakePackageConfigHelpers)
install(DIRECTORY include/saferl DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(SAFERL_INSTALL_TARGETS saferl saferl_plugin)
if(SAFERL_HAVE_MPI)
  list(APPEND SAFERL_INSTALL_TARGETS saferl_mpi)
endif()
install(TARGETS ${SAFERL_INSTALL_TARGETS} EXPORT saferlTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS saferl_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT saferlTargets NAMESPACE saferl:: FILE saferlTargets.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/saferl)
configure_package_config_file(cmake/saferlConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/saferlConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/saferl)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/saferlConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/saferlConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/saferlConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/saferl)
