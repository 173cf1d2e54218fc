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
