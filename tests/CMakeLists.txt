# Every tests/test_*.cpp is one GoogleTest executable under CTest.
# Label "unit" (also run under sanitizers in CI) for all but test_closed_loop*.cpp,
# which run whole scenarios and are labelled "closedloop", and test_figures.cpp, which
# runs the plot and report verbs (PLplot, cairo, fonts) and is labelled "figures" (as is
# test_stats.cpp, which draws with PLplot: fontconfig's leaks fail LeakSanitizer), and
# test_golden.cpp (outputs bit for bit against tests/golden/), labelled "golden", and
# test_envelope.cpp (the robust autopilot's shipped studies of issue 13's items 1 to 8,
# run whole against the envelope they measured): its tests of items 1, 2, 3, 5's 20 seeds,
# 6 and 7 as test_envelope, labelled "envelope" (under a minute: the issue asks its label
# under two), and its 100-seed campaigns and sea studies as test_envelope_studies,
# labelled "studies" (about two and a half minutes on a 2.0 GHz core pair).
find_package(PNG REQUIRED)
file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${_tests})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE tl_sim GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE TL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             TL_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(name MATCHES "^test_(analysis|figures|golden|closed_loop_summary_finite)")
    target_link_libraries(${name} PRIVATE tl_analysis nlohmann_json::nlohmann_json PNG::PNG)
  endif()
  if(name MATCHES "^test_(campaign|sweep|fuzz_regressions|envelope)")
    target_link_libraries(${name} PRIVATE tl_campaign)
  endif()
  if(name STREQUAL "test_stats")
    target_link_libraries(${name} PRIVATE tl_stats PNG::PNG)
  endif()
  if(name STREQUAL "test_envelope")
    set(_long "Envelope.Items5And4WhereThePlanStartsOnSensors:Envelope.Items5And4And8TheEstimatorsForgettingAndFilter:Envelope.Items5And4TheAttitudeLoop:Envelope.Item8TheSeaHoldGainsAndMemory")
    add_test(NAME ${name} COMMAND ${name} --gtest_filter=-${_long})
    add_test(NAME test_envelope_studies COMMAND ${name} --gtest_filter=${_long})
    set_tests_properties(test_envelope_studies PROPERTIES LABELS studies)
  else()
    add_test(NAME ${name} COMMAND ${name})
  endif()
  if(name MATCHES "^test_closed_loop")
    set_tests_properties(${name} PROPERTIES LABELS closedloop)
  elseif(name STREQUAL "test_golden")
    set_tests_properties(${name} PROPERTIES LABELS golden)
  elseif(name STREQUAL "test_envelope")
    set_tests_properties(${name} PROPERTIES LABELS envelope)
  elseif(name STREQUAL "test_sweep")
    # The sweep command as a user runs it: threads, mpirun, SIGKILL and resume.
    set_tests_properties(${name} PROPERTIES LABELS campaign)
  elseif(name STREQUAL "test_figures" OR name STREQUAL "test_stats")
    set_tests_properties(${name} PROPERTIES LABELS figures)
  else()
    set_tests_properties(${name} PROPERTIES LABELS unit)
  endif()
endforeach()

# The report in a real browser: headless Debian Chromium driven by playwright-core
# (report/node_modules, installed by the build's npm ci). Label "browser".
add_test(NAME browser_report
         COMMAND ${TL_NODE} --test ${PROJECT_SOURCE_DIR}/tests/browser/report.test.mjs)
set_tests_properties(browser_report PROPERTIES LABELS browser TIMEOUT 300
                     ENVIRONMENT "TL_BINARY_DIR=${PROJECT_BINARY_DIR}")
