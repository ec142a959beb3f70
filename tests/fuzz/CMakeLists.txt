# libFuzzer targets (clang; TL_FUZZ=ON in the top CMakeLists.txt, which instruments the
# project's libraries with -fsanitize=fuzzer-no-link,address,undefined). scripts/fuzz.sh
# builds and runs them; the harness bodies (harness.h) also run in test_fuzz_regressions.
foreach(h fuzz_scenario fuzz_inputs_csv fuzz_sweep_spec)
  add_executable(${h} ${h}.cpp)
  target_link_libraries(${h} PRIVATE tl_config)
  target_link_options(${h} PRIVATE -fsanitize=fuzzer)
endforeach()
# The campaign sweep spec (issue 10): tl::Campaign.
target_link_libraries(fuzz_sweep_spec PRIVATE tl_campaign)
