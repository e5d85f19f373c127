# libFuzzer targets, one per parser (tests/fuzz/fuzz_*.cpp). Needs clang:
#   CC=clang CXX=clang++ cmake -DLABANSEG_BUILD_FUZZERS=ON ...
# .ci/run builds them and runs each for a bounded time on a seed corpus of real and malformed files.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LABANSEG_BUILD_FUZZERS needs clang (libFuzzer)")
endif()
file(GLOB FUZZ_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp")
foreach(source ${FUZZ_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE labanseg::io)  # every parser lives in the io concern
endforeach()
