# The work-precision benchmark (a program, not a test): validation/bench/bench.sh runs it.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/baselines.c)
  add_executable(setae_bench bench.c baselines.c)
  target_link_libraries(setae_bench PRIVATE setae)
  setae_warnings(setae_bench)
endif()
