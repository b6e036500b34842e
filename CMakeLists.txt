# CMake build: the same static library, `reschunk` program and test binary as the Makefile.
#   cmake -B build-cmake -DRESCHUNK_NATIVE=ON -DRESCHUNK_WERROR=OFF && cmake --build build-cmake -j
#   ctest --test-dir build-cmake
cmake_minimum_required(VERSION 3.20)
project(reschunk C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3")

option(RESCHUNK_NATIVE "compile with -march=native" ON)
option(RESCHUNK_WERROR "treat warnings as errors" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off -fno-math-errno)
if(RESCHUNK_NATIVE)
  add_compile_options(-march=native)
endif()
if(RESCHUNK_WERROR)
  add_compile_options(-Werror)
endif()

find_package(Threads REQUIRED)

file(GLOB_RECURSE LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cpp)
list(FILTER LIB_SOURCES EXCLUDE REGEX "/src/app/")
list(FILTER LIB_SOURCES EXCLUDE REGEX "/src/infer/")
# The inference core (docs/inference.md): no exceptions, no RTTI; links into C with -lm alone.
# It calls the kernel layer's forwards: those kernel files are compiled again with its flags.
file(GLOB_RECURSE INFER_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/infer/*.cpp)
foreach(k activations batch_norm gc_layer gemm gemm_micro graph_conv pono reduce residual_chunks)
  list(APPEND INFER_SOURCES ${CMAKE_SOURCE_DIR}/src/kernels/${k}.cpp)
endforeach()
file(GLOB_RECURSE APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/app/*.cpp)
file(GLOB_RECURSE TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*.cpp)

# The GEMM micro-kernel's own options (its fused multiply-adds are explicit; docs/numerics.md).
# Some AVX-512 targets default to 256-bit vectors, which makes the 9x32 kernel block spill.
set(KERNEL_OPTIONS)
if(RESCHUNK_NATIVE)
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS -march=native)
  check_cxx_source_compiles("#ifndef __AVX512F__\n#error no\n#endif\nint main(){}" RESCHUNK_HAS_AVX512)
  unset(CMAKE_REQUIRED_FLAGS)
  if(RESCHUNK_HAS_AVX512)
    list(APPEND KERNEL_OPTIONS -mprefer-vector-width=512)
  endif()
endif()
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/kernels/gemm_micro.cpp PROPERTIES COMPILE_OPTIONS "${KERNEL_OPTIONS}")

add_library(reschunk_lib STATIC ${LIB_SOURCES})
set_target_properties(reschunk_lib PROPERTIES OUTPUT_NAME reschunk)
target_include_directories(reschunk_lib PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(reschunk_lib PUBLIC Threads::Threads)

add_library(reschunk_infer STATIC ${INFER_SOURCES})
target_include_directories(reschunk_infer PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_compile_options(reschunk_infer PRIVATE -fno-exceptions -fno-rtti)
target_link_libraries(reschunk_lib PUBLIC reschunk_infer)

# The documented C example, built with the C compiler against the header and -lm only.
add_executable(infer_example ${CMAKE_SOURCE_DIR}/docs/examples/infer_example.c)
set_target_properties(infer_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON LINKER_LANGUAGE C)
target_include_directories(infer_example PRIVATE ${CMAKE_SOURCE_DIR}/src/infer)
target_link_libraries(infer_example PRIVATE $<TARGET_FILE:reschunk_infer> m)
add_dependencies(infer_example reschunk_infer)

add_executable(reschunk ${APP_SOURCES})
target_link_libraries(reschunk PRIVATE reschunk_lib)

find_package(GTest)
if(GTest_FOUND)
  enable_testing()
  add_executable(reschunk_tests ${TEST_SOURCES})
  target_include_directories(reschunk_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_link_libraries(reschunk_tests PRIVATE reschunk_lib GTest::gtest GTest::gtest_main)
  add_test(NAME reschunk_tests COMMAND reschunk_tests)
  set_tests_properties(reschunk_tests PROPERTIES ENVIRONMENT
    "RESCHUNK_BIN=$<TARGET_FILE:reschunk>;RESCHUNK_INFER_EXAMPLE=$<TARGET_FILE:infer_example>;RESCHUNK_SOURCE=${CMAKE_SOURCE_DIR}")
else()
  message(WARNING "GoogleTest not found (Debian: apt-get install libgtest-dev): tests not built")
endif()
