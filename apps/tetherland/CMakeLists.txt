add_executable(tetherland main.cpp)
target_link_libraries(tetherland PRIVATE tl_sim tl_analysis tl_campaign tl_stats CLI11::CLI11)
set_target_properties(tetherland PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
