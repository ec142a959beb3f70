# Every tests/test_*.cpp is one GoogleTest executable under CTest.
# Label "unit" (also run under sanitizers in CI) for all but test_closed_loop*.cpp,
# which run whole scenarios and are labelled "closedloop".
file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${_tests})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE tl_sim GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE TL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             TL_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_test(NAME ${name} COMMAND ${name})
  if(name MATCHES "^test_closed_loop")
    set_tests_properties(${name} PROPERTIES LABELS closedloop)
  else()
    set_tests_properties(${name} PROPERTIES LABELS unit)
  endif()
endforeach()
