# The work-precision benchmark (a program, not a test): validation/bench/bench.sh runs it.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/baselines.c)
  add_executable(setae_bench bench.c baselines.c)
  target_link_libraries(setae_bench PRIVATE setae)
  setae_warnings(setae_bench)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/baselines.c)
  add_executable(setae_stability stability.c baselines.c)
  target_link_libraries(setae_stability PRIVATE setae)
  setae_warnings(setae_stability)
endif()
add_executable(setae_refconv refconv.c)
target_link_libraries(setae_refconv PRIVATE setae)
setae_warnings(setae_refconv)
add_executable(setae_scaling scaling.c)
target_link_libraries(setae_scaling PRIVATE setae)
setae_warnings(setae_scaling)
# The lattice product y = C x (setae/toeplitz.h), FFT against dense (a program, not a test):
#   build/validation/bench/setae_toeplitz_bench validation/toeplitz.csv, then
#   gnuplot -e "csv='validation/toeplitz.csv'; out='validation/fig/toeplitz.png'" validation/bench/toeplitz.gp
add_executable(setae_toeplitz_bench toeplitz_bench.c)
target_link_libraries(setae_toeplitz_bench PRIVATE setae)
setae_warnings(setae_toeplitz_bench)
# The contact solve of one time level (setae/contact.h): CG against N, warm start, the dense
# crossover (a program, not a test): build/validation/bench/setae_contact_bench validation/contact.csv
add_executable(setae_contact_bench contact_bench.c)
target_link_libraries(setae_contact_bench PRIVATE setae)
setae_warnings(setae_contact_bench)
# The discrete array without backing against the homogenized model as spacing/a -> 0 (issue 10,
# check 1): build/validation/bench/setae_discrete_homog validation/discrete_homog.csv
add_executable(setae_discrete_homog discrete_homog.c)
target_link_libraries(setae_discrete_homog PRIVATE setae)
setae_warnings(setae_discrete_homog)
# The half-space (Hertz) limit against the rigid base under a force step (issue 10, check 3):
#   build/validation/bench/setae_discrete_hertz validation/discrete_hertz.csv validation/discrete_hertz_conv.csv
add_executable(setae_discrete_hertz discrete_hertz.c)
target_link_libraries(setae_discrete_hertz PRIVATE setae)
setae_warnings(setae_discrete_hertz)
# The discrete pillar-array engine (issue 10; programs, not tests): cost against N, work-precision,
# and the backing / pull-off / contact-edge figures. validation/bench/discrete_bench.sh runs them.
add_library(setae_discrete_common STATIC discrete_common.c)
target_link_libraries(setae_discrete_common PUBLIC setae)
setae_warnings(setae_discrete_common)
foreach(prog discrete_bench discrete_wp discrete_figs discrete_reduced_bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${prog}.c)
    add_executable(setae_${prog} ${prog}.c)
    target_link_libraries(setae_${prog} PRIVATE setae_discrete_common m)
    setae_warnings(setae_${prog})
  endif()
endforeach()
# Fitting measured curves (issue 11; programs, not tests): the Section 6 worked example (SLP
# against Schapery at two speeds) and the speed of one fit. validation/bench/fit_figs.sh runs them.
add_executable(setae_fit_section6 fit_section6.c)
target_link_libraries(setae_fit_section6 PRIVATE setae GSL::gsl)
setae_warnings(setae_fit_section6)
add_executable(setae_fit_bench fit_bench.c)
target_link_libraries(setae_fit_bench PRIVATE setae GSL::gsl)
setae_warnings(setae_fit_bench)
# Validity maps of the Section 5 formulas (issue 13; a program, not a test): two threads,
#   build/validation/bench/setae_formulas_map models validation, then
#   gnuplot -e "dir='validation'" validation/bench/formulas_map.gp
find_package(Threads REQUIRED)
add_executable(setae_formulas_map formulas_map.c)
target_link_libraries(setae_formulas_map PRIVATE setae Threads::Threads)
setae_warnings(setae_formulas_map)
# Sweep throughput of the homogenized solver on the standard-solid Schapery scene, 1 and 2
# threads, direct unloading and IDA (issue 12; a program, not a test):
#   build/validation/bench/setae_throughput . validation/throughput.csv, then
#   gnuplot -e "csv='validation/throughput.csv'; out='validation/fig/throughput.png'" validation/bench/throughput.gp
find_package(Threads REQUIRED)
add_executable(setae_throughput throughput.c)
target_link_libraries(setae_throughput PRIVATE setae Threads::Threads)
setae_warnings(setae_throughput)
# Work against accuracy of the reduced engine, IDA and the recurrence (issue 19; a program, not a test):
#   build/validation/bench/setae_discrete_wp_reduced validation/discrete_wp_reduced.csv 3 1000 3000, then
#   gnuplot -e "csv='validation/discrete_wp_reduced.csv'; out='validation/fig/discrete_wp_reduced.png'" \
#     validation/bench/discrete_wp_reduced.gp
add_executable(setae_discrete_wp_reduced discrete_wp_reduced.c)
target_link_libraries(setae_discrete_wp_reduced PRIVATE setae_discrete_common m)
setae_warnings(setae_discrete_wp_reduced)
# Avalanche sizes and pull-off against N on a half-space, a flat plate on a square sample (issue 20;
# a program, not a test): build/validation/bench/setae_discrete_avalanche validation/discrete_avalanche.csv \
#   validation/discrete_avalanche_sizes.csv, then gnuplot -e "sum='validation/discrete_avalanche.csv'; \
#   sizes='validation/discrete_avalanche_sizes.csv'; out='validation/fig/discrete_avalanche.png'" \
#   validation/bench/discrete_avalanche.gp
add_executable(setae_discrete_avalanche discrete_avalanche.c)
target_link_libraries(setae_discrete_avalanche PRIVATE setae)
setae_warnings(setae_discrete_avalanche)
# issue 20: the fibre-bundle burst tail at N = 1e6 from setae's own Weibull strengths (a program,
# not a test): build/validation/bench/setae_fbm_bursts validation/fbm_bursts.csv 1000 5 1
add_executable(setae_fbm_bursts fbm_bursts.c)
target_link_libraries(setae_fbm_bursts PRIVATE setae)
setae_warnings(setae_fbm_bursts)
# The cyclic steady state (issue 22): Anderson against plain cycling and Newton-Krylov, for
# t_rest/theta from 0.01 to 10 (a program, not a test):
#   build/validation/bench/setae_cycles_bench validation/cycles.csv, then
#   gnuplot -e "csv='validation/cycles.csv'; out='validation/fig/cycles.png'" validation/bench/cycles.gp
add_executable(setae_cycles_bench cycles_bench.c)
target_link_libraries(setae_cycles_bench PRIVATE setae)
setae_warnings(setae_cycles_bench)
