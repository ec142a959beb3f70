# Google Benchmark targets (not part of the test run): build/tetherland_bench
add_executable(tetherland_bench bench_main.cpp)
target_link_libraries(tetherland_bench PRIVATE tl_sim tl_campaign benchmark::benchmark benchmark::benchmark_main)
set_target_properties(tetherland_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
