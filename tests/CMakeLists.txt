find_package(GTest REQUIRED)
include(GoogleTest)
find_package(OpenCASCADE REQUIRED)  # OpenCASCADE_INCLUDE_DIR for the io and synth tests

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
# issue 18 (cli helper): the error policy's library messages are tested in tests/cli too.
target_link_libraries(prehend_cli_tests PRIVATE prehend::twohand prehend::learn prehend::data SQLite::SQLite3)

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
prehend_tests(physics prehend::physics)  # issue 15: the two-palm hold
prehend_tests(data prehend::data prehend::features SQLite::SQLite3)

# The crowdsourcing server: in-process API, validation and load tests, and a kill test that
# runs build/bin/prehend serve as a child process (docs/serve.md).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB_TESTS REQUIRED IMPORTED_TARGET cpp-httplib)
prehend_tests(serve prehend::serve prehend::data prehend::io prehend::geometry
              PkgConfig::HTTPLIB_TESTS nlohmann_json::nlohmann_json Threads::Threads)
add_dependencies(prehend_serve_tests prehend)
target_include_directories(prehend_serve_tests PRIVATE ${CMAKE_SOURCE_DIR}/src)  # issue 17: ledger_test
target_link_libraries(prehend_serve_tests PRIVATE SQLite::SQLite3)  # issue 17: a busy database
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
# tests/robot/lift_test.cpp runs the MuJoCo lift (simulation)
prehend_tests(robot prehend::robot prehend::simulation prehend::synth prehend::io prehend::geometry nlohmann_json::nlohmann_json)
add_dependencies(prehend_robot_tests prehend)  # plan-hand CLI tests run the executable
prehend_tests(synth prehend::synth prehend::io prehend::geometry nlohmann_json::nlohmann_json
              TKernel TKMath TKG2d TKG3d TKGeomBase TKBRep TKGeomAlgo TKTopAlgo TKMesh TKPrim
              TKBO TKFillet TKShHealing)
target_include_directories(prehend_synth_tests SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_compile_options(prehend_synth_tests PRIVATE -Wno-deprecated-declarations)
add_dependencies(prehend_synth_tests prehend)
prehend_tests(body prehend::body)
# The bundled synthetic dataset's crowd (data/synthetic, docs/annotator.md): relabelling the
# bundled objects from the recipe's seed gives crowd.db and crowd.csv byte for byte.
add_test(NAME synthetic_dataset_crowd
         COMMAND ${CMAKE_SOURCE_DIR}/scripts/synthetic-dataset check-crowd $<TARGET_FILE:prehend>)
set_tests_properties(synthetic_dataset_crowd PROPERTIES TIMEOUT 600)
prehend_tests(comfort prehend::comfort prehend::body nlohmann_json::nlohmann_json)
add_dependencies(prehend_comfort_tests prehend)
prehend_tests(learn prehend::learn prehend::data nlohmann_json::nlohmann_json)
add_dependencies(prehend_learn_tests prehend)

# ---- PCL comparison (issue 7) ----------------------------------------------------------------
# Our SHOT against PCL 1.13's SHOTEstimationOMP (docs/shot.md); PCL is used only here and in
# bench/. Its own executable so that PCL's heavy headers stay out of the module tests. Debian's
# PCLConfig.cmake pulls in VTK, whose MPI target needs the C language: the target prehend::pcl
# (top-level CMakeLists.txt) takes the four PCL libraries directly instead.
add_executable(prehend_pcl_tests ${CMAKE_CURRENT_SOURCE_DIR}/pcl/shot_pcl_test.cpp)
target_include_directories(prehend_pcl_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(prehend_pcl_tests PRIVATE ${PREHEND_WARNINGS})
target_link_libraries(prehend_pcl_tests PRIVATE GTest::gtest_main prehend::features prehend_pcl_reference)
gtest_discover_tests(prehend_pcl_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# ---- twohand (issue 6): prediction, picture, report, and `prehend predict` end to end ---------
prehend_tests(twohand prehend::twohand prehend::learn prehend::features prehend::geometry prehend::synth
              prehend::io nlohmann_json::nlohmann_json)
add_dependencies(prehend_twohand_tests prehend)
prehend_tests(recognize prehend::recognize prehend::geometry prehend::io nlohmann_json::nlohmann_json)
add_dependencies(prehend_recognize_tests prehend)

# ---- batch (issue 10): the library in-process, and the command under mpirun -n 2 ----
prehend_tests(batch prehend::batch prehend::twohand prehend::learn prehend::io prehend::geometry
              nlohmann_json::nlohmann_json)
add_dependencies(prehend_batch_tests prehend)
# The mpirun test, when prehend_batch was built with MPI (src/batch/CMakeLists.txt).
get_target_property(_batch_mpi prehend_batch PREHEND_WITH_MPI)
if(_batch_mpi)
  find_program(PREHEND_MPIEXEC NAMES mpirun mpiexec HINTS ${MPIEXEC_EXECUTABLE})
  if(PREHEND_MPIEXEC)
    target_compile_definitions(prehend_batch_tests PRIVATE PREHEND_MPIEXEC="${PREHEND_MPIEXEC}")
  endif()
endif()

# ---- the C++ package (issue 20, docs/cpp-api.md): tests/package/package-test installs this
# build tree into a folder outside the repo, runs the installed command there, and builds and
# runs docs/cpp-api.md's example against it, with find_package(prehend) and with pkg-config.
string(MD5 _package_id "${CMAKE_BINARY_DIR}")
if(DEFINED ENV{TMPDIR} AND IS_DIRECTORY "$ENV{TMPDIR}")
  set(PREHEND_PACKAGE_WORK "$ENV{TMPDIR}/prehend-package-${_package_id}")
else()
  set(PREHEND_PACKAGE_WORK "/tmp/prehend-package-${_package_id}")
endif()
set(_package_test ${CMAKE_CURRENT_SOURCE_DIR}/package/package-test)
foreach(_step install predict example pkgconfig cleanup)
  add_test(NAME package_${_step}
           COMMAND ${_package_test} ${_step} ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${PREHEND_PACKAGE_WORK})
  set_tests_properties(package_${_step} PROPERTIES TIMEOUT 300)
endforeach()
set_tests_properties(package_install PROPERTIES FIXTURES_SETUP prehend_package)
set_tests_properties(package_cleanup PROPERTIES FIXTURES_CLEANUP prehend_package)
set_tests_properties(package_predict package_example package_pkgconfig PROPERTIES
                     FIXTURES_REQUIRED prehend_package)

# ---- docs/architecture.md's module graph is the one the targets make (scripts/module-graph) ----
add_test(NAME module_graph_docs
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/module-graph --check ${PROJECT_BINARY_DIR}/module-graph.txt)
# ---- end of the cmake helper's block

# ---- issue 18 (code shape, helper "code"): scripts/check-code-shape over src/ and
# include/prehend, and the script's own tests on small trees (CodeShapeScript).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# CodeShape: no function in src/ over the limit, no namespace-scope `using` in a public header
# (the limit is in the script; docs/testing.md "Code shape").
add_test(NAME CodeShape
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check-code-shape ${PROJECT_SOURCE_DIR})
add_test(NAME CodeShapeScript
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/code_shape/check_code_shape_test.py)
