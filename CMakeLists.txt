cmake_minimum_required(VERSION 3.22)
project(tetherland VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(TL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TL_BENCH "Build the Google Benchmark targets" ON)
option(TL_FUZZ "Build the libFuzzer harnesses under tests/fuzz (clang only; scripts/fuzz.sh)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
# Resolve shared-library symbols at load time (full RELRO), not lazily inside the first
# simulated steps, where the binding would be timed as simulation.
add_link_options(-Wl,-z,relro,-z,now)
if(TL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# Fuzzing: every library instrumented for libFuzzer's coverage, ASan and UBSan (a UBSan
# report is a crash); the fuzz targets link libFuzzer itself (tests/fuzz/CMakeLists.txt).
if(TL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TL_FUZZ=ON needs clang (CXX=clang++): libFuzzer is part of clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined,float-cast-overflow
                      -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(GSL 2 REQUIRED)  # the sea's spectra (integration) and, later, the recorded deck's splines
find_package(GTest REQUIRED)

add_subdirectory(src/tl)
add_subdirectory(src/tl/analysis)
add_subdirectory(src/tl/campaign)
add_subdirectory(apps/tetherland)

enable_testing()
add_subdirectory(tests)
if(TL_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(TL_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
