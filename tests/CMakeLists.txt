find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per module folder.
function(lcokit_test module)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cc)
  if(NOT sources)
    return()
  endif()
  add_executable(${module}_test ${sources})
  target_link_libraries(${module}_test PRIVATE ${ARGN} GTest::gtest_main lcokit_warnings)
  target_compile_definitions(${module}_test PRIVATE
    LCOKIT_SOURCE_DIR="${CMAKE_SOURCE_DIR}" LCOKIT_LCO_BINARY="$<TARGET_FILE:lco>")
  # OpenMP threads sleep instead of spinning while they wait: ctest runs tests side by side on
  # the 2 cores, and spinning threads of one test would steal the other's core.
  gtest_discover_tests(${module}_test DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
endfunction()

lcokit_test(core lcokit::core)
lcokit_test(structure lcokit::structure)
lcokit_test(aero lcokit::aero)
lcokit_test(cfd lcokit::cfd)
lcokit_test(march lcokit::march lcokit::coupling)
lcokit_test(coupling lcokit::coupling lcokit::march lcokit::config)
lcokit_test(continuation lcokit::continuation)
lcokit_test(hb lcokit::hb lcokit::config lcokit::march)
lcokit_test(config lcokit::config)
lcokit_test(cli lcokit::config lcokit::io)
lcokit_test(fit lcokit::fit)
lcokit_test(io lcokit::io)
lcokit_test(rom lcokit::rom)
lcokit_test(sweep lcokit::sweep lcokit::io)
lcokit_test(spot lcokit::spot lcokit::io)
if(TARGET cli_test)
  add_dependencies(cli_test lco)
endif()
