# Tests of the plugin (plugin/): the C ABI as bindings use it.
#   plugin_api_tests        doctest: misuse (null/freed/other-kind handles, wrong sizes, files that
#                           are not models, bad skeletons), roles, threads, offline methods
#   plugin_c99_*            a C99 program (-std=c99 -pedantic -Werror) streams a whole take and
#                           segments it offline; it must get the C++ library's events and segments
#   plugin_ctypes_86_01     Python ctypes streams 86_01 and prints the events (same check)
#   plugin_mono_86_01       the Unity binding (plugin/bindings/unity) under Mono streams 86_01 and
#                           segments it offline (same checks), misuse from C#, its cost per push
#   plugin_exports          liblabanseg exports the labanseg_* functions of labanseg.h and nothing else
#   plugin_install_consumer cmake --install to a temporary prefix, then a project outside the tree
#                           uses find_package(labanseg) for labanseg::runtime and labanseg::plugin
# The reference files come from plugin_reference (the C++ library on the same take) as CTest
# fixtures. 86_01 needs the shared data (SKIPPED without it; a failure under LABANSEG_REQUIRE_DATA=1).
set(model ${PROJECT_SOURCE_DIR}/assets/models/effort.lsm)

add_executable(plugin_api_tests plugin_api_test.cpp)
target_link_libraries(plugin_api_tests PRIVATE labanseg::plugin labanseg::authoring labanseg_test_main)
labanseg_warnings(plugin_api_tests)
add_test(NAME plugin_api_tests COMMAND plugin_api_tests)

add_executable(plugin_reference plugin_reference.cpp)
target_link_libraries(plugin_reference PRIVATE labanseg::authoring)
labanseg_warnings(plugin_reference)

add_executable(plugin_c99_stream c_stream_test.c)
target_link_libraries(plugin_c99_stream PRIVATE labanseg::plugin m)
set_target_properties(plugin_c99_stream PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(plugin_c99_stream PRIVATE -std=c99 -pedantic -Wall -Wextra -Wconversion -Werror)

set(ref_dir ${CMAKE_CURRENT_BINARY_DIR}/reference)
file(MAKE_DIRECTORY ${ref_dir})
# name  take  extra reference args
set(cases "sample|${PROJECT_SOURCE_DIR}/assets/takes/sample.bvh|"
          "86_01|${LABANSEG_SHARED_DATA}/cmu86/86_01.amc|--skip-if-missing")
foreach(c ${cases})
  string(REPLACE "|" ";" parts "${c}")
  list(GET parts 0 name)
  list(GET parts 1 take)
  list(LENGTH parts n)
  set(extra "")
  if(n GREATER 2)
    list(GET parts 2 extra)
  endif()
  add_test(NAME plugin_reference_${name} COMMAND plugin_reference ${take} ${model} ${ref_dir}/${name} ${extra})
  set_tests_properties(plugin_reference_${name} PROPERTIES FIXTURES_SETUP plugin_ref_${name})
  add_test(NAME plugin_c99_${name} COMMAND plugin_c99_stream ${model} ${ref_dir}/${name})
  set_tests_properties(plugin_c99_${name} PROPERTIES FIXTURES_REQUIRED plugin_ref_${name}
                       PASS_REGULAR_EXPRESSION "c_stream_test: OK|SKIPPED")
endforeach()

find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME plugin_ctypes_86_01 COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/ctypes_stream.py
           $<TARGET_FILE:labanseg_plugin> ${model} ${ref_dir}/86_01)
  set(ctypes_env "")
  if(LABANSEG_SANITIZE)
    # An ASan-instrumented shared library in an uninstrumented interpreter: the runtime goes first.
    # Leak checking stays off for this one process: the interpreter keeps its own objects until
    # exit and does not free them. The same library calls are leak-checked in plugin_api_tests
    # and plugin_c99_*.
    set(ctypes_env "LD_PRELOAD=${LABANSEG_ASAN_RUNTIME};ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
  set_tests_properties(plugin_ctypes_86_01 PROPERTIES FIXTURES_REQUIRED plugin_ref_86_01
                       PASS_REGULAR_EXPRESSION "ctypes_stream: OK|SKIPPED" ENVIRONMENT "${ctypes_env}")
else()
  message(STATUS "plugin ctypes test: no python3; not registered")
endif()

# The Unity binding run by Mono: cs_stream_test.exe (compiled by mcs against Labanseg.dll, only
# the binding's public API) loads liblabanseg.so by its DllImport name "labanseg" from
# LD_LIBRARY_PATH. Without mcs or mono: SKIPPED (exit 77) with a message, a failure under
# LABANSEG_REQUIRE_DATA=1 (CI, where .ci/install-deps installs mono-mcs and mono-runtime).
find_program(LABANSEG_MONO mono)
if(TARGET labanseg_unity_binding AND LABANSEG_MONO)
  get_target_property(binding_dll labanseg_unity_binding ASSEMBLY_FILE)
  get_filename_component(binding_dir ${binding_dll} DIRECTORY)
  set(cs_sources cs_stream_test.cs cs_reference_files.cs cs_push_cost.cs)
  list(TRANSFORM cs_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
  set(cs_exe ${CMAKE_CURRENT_BINARY_DIR}/cs_stream_test.exe)
  add_custom_command(OUTPUT ${cs_exe}
    COMMAND ${LABANSEG_MCS} ${LABANSEG_MCS_FLAGS} -reference:${binding_dll} -out:${cs_exe} ${cs_sources}
    DEPENDS ${cs_sources} ${binding_dll} labanseg_unity_binding
    COMMENT "mcs: cs_stream_test.exe"
    VERBATIM)
  add_custom_target(plugin_cs_stream_test ALL DEPENDS ${cs_exe})
  set(mono_env "LD_LIBRARY_PATH=$<TARGET_FILE_DIR:labanseg_plugin>" "MONO_PATH=${binding_dir}")
  if(LABANSEG_SANITIZE)
    # As for ctypes: the ASan runtime first, no leak check of the host process; Mono turns its
    # own SIGSEGVs into NullReferenceExceptions, so ASan leaves that signal to it.
    list(APPEND mono_env "LD_PRELOAD=${LABANSEG_ASAN_RUNTIME}"
         "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:handle_segv=0:allow_user_segv_handler=1")
  endif()
  add_test(NAME plugin_mono_86_01 COMMAND ${LABANSEG_MONO} ${cs_exe} ${model} ${ref_dir}/86_01)
  set_tests_properties(plugin_mono_86_01 PROPERTIES FIXTURES_REQUIRED plugin_ref_86_01
                       PASS_REGULAR_EXPRESSION "cs_stream_test: OK|SKIPPED" ENVIRONMENT "${mono_env}")
else()
  add_test(NAME plugin_mono_86_01
           COMMAND sh -c "if [ \"$LABANSEG_REQUIRE_DATA\" = 1 ]; then echo 'plugin_mono_86_01: mcs or mono was not found when cmake ran (LABANSEG_REQUIRE_DATA=1: required)' >&2; exit 1; fi; echo 'SKIPPED plugin_mono_86_01: mcs or mono was not found when cmake ran (Debian: mono-mcs mono-runtime); the Unity binding is not checked'; exit 77")
  set_tests_properties(plugin_mono_86_01 PROPERTIES SKIP_RETURN_CODE 77)
endif()

add_test(NAME plugin_exports COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/exports_check.sh
         $<TARGET_FILE:labanseg_plugin> ${PROJECT_SOURCE_DIR}/plugin/include/labanseg/labanseg.h)

set(consumer_flags "")
if(LABANSEG_SANITIZE)
  set(consumer_flags "-fsanitize=address,undefined")
endif()
add_test(NAME plugin_install_consumer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer.sh
         ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/consumer
         ${CMAKE_CURRENT_BINARY_DIR}/install_consumer ${model} "${consumer_flags}")
set_tests_properties(plugin_install_consumer PROPERTIES TIMEOUT 600)
