find_package(benchmark REQUIRED)
file(GLOB PREHEND_BENCH_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(prehend_bench ${PREHEND_BENCH_SRC})
target_compile_options(prehend_bench PRIVATE ${PREHEND_WARNINGS})
target_compile_definitions(prehend_bench PRIVATE PREHEND_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  PREHEND_TEST_CACHE="${CMAKE_SOURCE_DIR}/.cache/test-models")
target_link_libraries(prehend_bench PRIVATE prehend::io prehend::geometry benchmark::benchmark)
