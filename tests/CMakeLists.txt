# Unit and closed-loop tests. Label "unit" marks those that CI also runs under sanitizers.
function(tl_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE tl_sim GTest::gtest_main)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "${ARGN}")
endfunction()

tl_test(test_smoke unit)
