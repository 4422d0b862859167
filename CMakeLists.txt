cmake_minimum_required(VERSION 3.20)
project(lcokit VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(LCOKIT_BUILD_TESTS "Build the test suite" ON)
option(LCOKIT_BUILD_BENCHMARKS "Build the benchmarks" ON)

# Every dependency is a Debian package (scripts/setup installs them); nothing is downloaded.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
find_package(SUNDIALS REQUIRED)
find_package(Boost REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(fmt REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_package(OpenMP REQUIRED)  # Both cores for the flow solver (libgomp comes with g++).
find_package(SQLiteCpp REQUIRED)  # The sweep store (Debian libsqlitecpp-dev).
# Distributed sweeps (Debian libopenmpi-dev); optional: without it `lco sweep` runs threads only.
option(LCOKIT_WITH_MPI "Build the MPI sweep runner" ON)
if(LCOKIT_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
endif()

add_library(lcokit_warnings INTERFACE)
target_compile_options(lcokit_warnings INTERFACE -Wall -Wextra)

# One module = one folder = one target = one namespace. Dependencies point one way:
#   core -> structure, aero (analytic models and identified ROMs), cfd, continuation, fit
#   structure, aero, cfd -> coupling -> march -> hb (with continuation)
#   march, coupling, cfd -> config (the case file and the Options it gives)
#   config, march -> rom (training datasets, excitation design, importers, campaigns, ROMs)
#   config, hb -> sweep (batch sweeps: spec, sampling, the SQLite store, threads and MPI)
#   config, hb, march -> spot (spot checks: coupled runs started on predicted cycles)
#   config, hb, fit, rom, sweep, spot -> io (output folders, result files, plots, reports) -> cli.
function(lcokit_module name)
  cmake_parse_arguments(M "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${name}/*.cc)
  add_library(lcokit_${name} ${sources})
  add_library(lcokit::${name} ALIAS lcokit_${name})
  target_include_directories(lcokit_${name} PUBLIC ${CMAKE_SOURCE_DIR}/include)
  target_compile_features(lcokit_${name} PUBLIC cxx_std_20)
  target_link_libraries(lcokit_${name} PUBLIC ${M_DEPS} PRIVATE ${M_PRIVATE_DEPS} lcokit_warnings)
endfunction()

lcokit_module(core DEPS Eigen3::Eigen Ceres::ceres fmt::fmt)
target_compile_definitions(lcokit_core PRIVATE LCOKIT_VERSION="${PROJECT_VERSION}")
lcokit_module(structure DEPS lcokit::core)
lcokit_module(aero DEPS lcokit::core nlohmann_json::nlohmann_json)
lcokit_module(cfd DEPS lcokit::core PRIVATE_DEPS OpenMP::OpenMP_CXX PkgConfig::FFTW3)
lcokit_module(coupling DEPS lcokit::structure lcokit::aero lcokit::cfd)
lcokit_module(march DEPS lcokit::coupling
  PRIVATE_DEPS SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared
               SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
               PkgConfig::FFTW3 Boost::boost)
lcokit_module(continuation DEPS lcokit::core)
lcokit_module(hb DEPS lcokit::continuation lcokit::march PRIVATE_DEPS PkgConfig::FFTW3)
lcokit_module(config DEPS lcokit::march lcokit::coupling lcokit::cfd
  PRIVATE_DEPS tomlplusplus::tomlplusplus)
lcokit_module(fit DEPS lcokit::core PRIVATE_DEPS Ceres::ceres NLopt::nlopt)
lcokit_module(rom DEPS lcokit::config lcokit::march nlohmann_json::nlohmann_json
  PRIVATE_DEPS PkgConfig::FFTW3 tomlplusplus::tomlplusplus NLopt::nlopt)
lcokit_module(sweep DEPS lcokit::config lcokit::hb nlohmann_json::nlohmann_json
  PRIVATE_DEPS SQLiteCpp tomlplusplus::tomlplusplus Boost::boost)
if(MPI_CXX_FOUND)
  target_link_libraries(lcokit_sweep PRIVATE MPI::MPI_CXX)
  target_compile_definitions(lcokit_sweep PRIVATE LCOKIT_HAVE_MPI=1)
endif()
lcokit_module(spot DEPS lcokit::config lcokit::hb lcokit::march nlohmann_json::nlohmann_json)
lcokit_module(io DEPS lcokit::config lcokit::hb lcokit::fit lcokit::rom lcokit::sweep lcokit::spot
  nlohmann_json::nlohmann_json)
lcokit_module(cli DEPS lcokit::io PRIVATE_DEPS CLI11::CLI11)

add_executable(lco ${CMAKE_SOURCE_DIR}/src/cli/main/lco_main.cc)
target_link_libraries(lco PRIVATE lcokit::cli lcokit_warnings)

if(LCOKIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LCOKIT_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND AND EXISTS ${CMAKE_SOURCE_DIR}/studies/perf/CMakeLists.txt)
    add_subdirectory(studies/perf)
  endif()
endif()
