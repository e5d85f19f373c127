# How CTest runs a program that opens a GL window: under Xvfb, on Mesa's llvmpipe.
#   labanseg_gl_command(OUT)  sets OUT to the command prefix: xvfb-run, and in a sanitizer build
#                             `env LD_PRELOAD=<ASan runtime>:<Mesa's DRI driver>` (empty when
#                             xvfb-run is missing: callers skip their GL tests then).
#   LABANSEG_ASAN_RUNTIME     the ASan runtime a sanitizer build links (gcc), for processes that
#                             load our instrumented code into an uninstrumented program.
#   LABANSEG_GL_PRELOAD       what the prefix preloads, for scripts that start GL programs.
#
# Why the driver is preloaded: Mesa unloads its DRI driver (and LLVM with it) when the display
# closes, before LeakSanitizer's check at exit, so the blocks the driver's static data still
# pointed to (56-byte blocks from shader compilation, seen in editor_ui_tests and editor_cli)
# were reported as leaks. Preloaded, the driver stays mapped and they stay reachable: no
# suppression is needed for them. The ASan runtime must come first among preloaded libraries.
find_program(XVFB_RUN xvfb-run)
set(LABANSEG_ASAN_RUNTIME "")
set(LABANSEG_GL_PRELOAD "")
if(LABANSEG_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE LABANSEG_ASAN_RUNTIME OUTPUT_STRIP_TRAILING_WHITESPACE)
  find_file(LABANSEG_DRI_DRIVER swrast_dri.so
            PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/dri /usr/lib/dri NO_DEFAULT_PATH)
  if(LABANSEG_DRI_DRIVER)
    set(LABANSEG_GL_PRELOAD "${LABANSEG_ASAN_RUNTIME}:${LABANSEG_DRI_DRIVER}")
  else()
    message(WARNING "swrast_dri.so not found (libgl1-mesa-dri): GL tests may report Mesa's leaks")
  endif()
endif()

function(labanseg_gl_command out)
  if(NOT XVFB_RUN)
    set(${out} "" PARENT_SCOPE)
    return()
  endif()
  set(command ${XVFB_RUN} -a -s "-screen 0 1600x900x24")
  if(LABANSEG_GL_PRELOAD)
    list(APPEND command env "LD_PRELOAD=${LABANSEG_GL_PRELOAD}")
  endif()
  set(${out} ${command} PARENT_SCOPE)
endfunction()
