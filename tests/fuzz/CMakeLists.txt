# Fuzz targets (libFuzzer; SETAE_FUZZ=ON, clang only). The library is built with coverage
# instrumentation and ASan + UBSan; each target links libFuzzer. A new target is one line:
# setae_fuzz_target(NAME) for NAME.c in this folder. Run them with tests/fuzz/run.sh.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SETAE_FUZZ needs clang and libFuzzer (packages clang, libclang-rt-dev): "
                      "configure with -DCMAKE_C_COMPILER=clang")
endif()

set(SETAE_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                          -fno-omit-frame-pointer)
# The library's sources are compiled once, by the object library setae_objects (the static and
# shared libraries only collect its objects): the instrumentation goes there, or libsetae has no
# coverage counters and no sanitizers and the fuzzers see only their own harness.
# check_instrumented.sh (ctest fuzz_instrumented) fails when an object lacks them.
target_compile_options(setae_objects PRIVATE -fsanitize=fuzzer-no-link ${SETAE_FUZZ_SANITIZERS})
target_link_options(setae INTERFACE -fsanitize=address,undefined)
target_link_options(setae_shared PRIVATE -fsanitize=address,undefined)

# The seed corpus, read from the source tree (libFuzzer writes new inputs only to the first
# corpus directory, a scratch one: see run.sh).
set(SETAE_FUZZ_SEEDS ${PROJECT_SOURCE_DIR}/models ${PROJECT_SOURCE_DIR}/tests/inputs)

function(setae_fuzz_target name)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE setae)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src/lib)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${SETAE_FUZZ_SANITIZERS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  setae_warnings(${name})
  # a smoke test: every seed once (no fuzzing), so ctest catches a seed that crashes
  add_test(NAME ${name}_seeds COMMAND ${name} -runs=0 ${SETAE_FUZZ_SEEDS})
  set_tests_properties(${name}_seeds PROPERTIES LABELS fuzz)
endfunction()

setae_fuzz_target(fuzz_scene)
setae_fuzz_target(fuzz_solver)
setae_fuzz_target(fuzz_fitdata)
setae_fuzz_target(fuzz_lines)

# every object of libsetae carries sanitizer coverage (and ASan) instrumentation
add_test(NAME fuzz_instrumented
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_instrumented.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(fuzz_instrumented PROPERTIES LABELS fuzz)
