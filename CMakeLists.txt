cmake_minimum_required(VERSION 3.20)
project(heartcal VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

# Release by default; "Sanitize" is an ASan+UBSan build the test suite also passes.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
set(CMAKE_CXX_FLAGS_SANITIZE "-O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined")
set(CMAKE_C_FLAGS_SANITIZE "${CMAKE_CXX_FLAGS_SANITIZE}")
set(CMAKE_EXE_LINKER_FLAGS_SANITIZE "-fsanitize=address,undefined")
set(CMAKE_SHARED_LINKER_FLAGS_SANITIZE "-fsanitize=address,undefined")
# "Fuzz" (Clang): the same sanitizers with libFuzzer's coverage, for tests/fuzz (scripts/fuzz.sh).
set(CMAKE_CXX_FLAGS_FUZZ "${CMAKE_CXX_FLAGS_SANITIZE} -fsanitize=fuzzer-no-link")
set(CMAKE_C_FLAGS_FUZZ "${CMAKE_CXX_FLAGS_FUZZ}")
set(CMAKE_EXE_LINKER_FLAGS_FUZZ "-fsanitize=address,undefined")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CHOLMOD REQUIRED)
find_package(CGAL 5.5 REQUIRED COMPONENTS ImageIO)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc)
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOLegacy ImagingCore
             ImagingGeneral ImagingMorphological)
find_package(NiftiIO MODULE REQUIRED)
find_package(yaml-cpp 0.7 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
find_package(NLopt 2.7 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(EXPAT REQUIRED)
find_package(GTest REQUIRED)

add_compile_options(-Wall -Wextra)

add_subdirectory(lib/heart)
add_subdirectory(tools)
add_subdirectory(bench)

# Not CTest's BUILD_TESTING: a dependency's config leaves it OFF in the cache.
option(HEART_TESTS "Build the test suite" ON)
option(HEART_FUZZ "Build the libFuzzer harnesses (Clang; scripts/fuzz.sh)" OFF)
if(HEART_TESTS)
  enable_testing()
  add_subdirectory(tests)
elseif(HEART_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
