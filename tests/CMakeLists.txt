find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per module folder: tests/<module>/*_test.cpp. Test helpers shared by
# a module's tests live next to them as *.h / non-test .cpp files.
function(prehend_tests module)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  add_executable(prehend_${module}_tests ${_src})
  target_compile_options(prehend_${module}_tests PRIVATE ${PREHEND_WARNINGS})
  target_include_directories(prehend_${module}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(prehend_${module}_tests PRIVATE
    PREHEND_BIN="$<TARGET_FILE:prehend>"
    PREHEND_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    PREHEND_TEST_CACHE="${CMAKE_SOURCE_DIR}/.cache/test-models")
  target_link_libraries(prehend_${module}_tests PRIVATE GTest::gtest_main ${ARGN})
  gtest_discover_tests(prehend_${module}_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

prehend_tests(geometry prehend::geometry)
prehend_tests(io prehend::io prehend::geometry TKernel TKMath TKG2d TKG3d TKGeomBase TKBRep
              TKGeomAlgo TKTopAlgo TKMesh TKPrim TKBO TKFillet TKShHealing TKXSBase TKSTEP TKSTEPBase TKIGES TKSTL)
target_include_directories(prehend_io_tests SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_compile_options(prehend_io_tests PRIVATE -Wno-deprecated-declarations)
prehend_tests(cli prehend::io nlohmann_json::nlohmann_json)
add_dependencies(prehend_cli_tests prehend)

# Real models nobody here made (Debian's occt-misc and libcgal-demo): the fixture fetches them.
set(PREHEND_MODEL_CACHE ${CMAKE_SOURCE_DIR}/.cache/test-models)
add_test(NAME fetch_test_models COMMAND ${CMAKE_SOURCE_DIR}/scripts/fetch-test-models ${PREHEND_MODEL_CACHE})
set_tests_properties(fetch_test_models PROPERTIES FIXTURES_SETUP test_models TIMEOUT 600)
file(GLOB _real_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/real/*.cpp)
add_executable(prehend_real_tests ${_real_src})
target_compile_options(prehend_real_tests PRIVATE ${PREHEND_WARNINGS})
target_compile_definitions(prehend_real_tests PRIVATE PREHEND_TEST_CACHE="${PREHEND_MODEL_CACHE}")
target_link_libraries(prehend_real_tests PRIVATE GTest::gtest_main prehend::io prehend::geometry)
gtest_discover_tests(prehend_real_tests DISCOVERY_TIMEOUT 60 PROPERTIES FIXTURES_REQUIRED test_models TIMEOUT 900)

prehend_tests(features prehend::features)
prehend_tests(data prehend::data prehend::features SQLite::SQLite3)

# The crowdsourcing server: in-process API, validation and load tests, and a kill test that
# runs build/bin/prehend serve as a child process (docs/serve.md).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB_TESTS REQUIRED IMPORTED_TARGET cpp-httplib)
prehend_tests(serve prehend::serve prehend::data prehend::io prehend::geometry
              PkgConfig::HTTPLIB_TESTS nlohmann_json::nlohmann_json Threads::Threads)
add_dependencies(prehend_serve_tests prehend)
# The annotator page in Debian's chromium (playwright-core): needs the built pages (make web)
# and web/node_modules (npm ci); it starts its own `prehend serve` on a free loopback port.
find_program(PREHEND_NODE node)
if(PREHEND_NODE)
  add_test(NAME web_annotate_browser
           COMMAND ${PREHEND_NODE} ${CMAKE_SOURCE_DIR}/web/tests/annotate.test.mjs $<TARGET_FILE:prehend>)
  set_tests_properties(web_annotate_browser PROPERTIES TIMEOUT 180)
else()
  message(WARNING "node not found: the browser test web_annotate_browser is not registered (scripts/install-deps)")
endif()
prehend_tests(robot prehend::robot)
prehend_tests(synth prehend::synth prehend::io prehend::geometry nlohmann_json::nlohmann_json
              TKernel TKMath TKG2d TKG3d TKGeomBase TKBRep TKGeomAlgo TKTopAlgo TKMesh TKPrim
              TKBO TKFillet TKShHealing)
target_include_directories(prehend_synth_tests SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_compile_options(prehend_synth_tests PRIVATE -Wno-deprecated-declarations)
add_dependencies(prehend_synth_tests prehend)
prehend_tests(body prehend::body)
