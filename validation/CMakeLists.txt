# validation/: programs that check the paper's formulas against the solver.
# Section 5 (eqs. 61-90): asymptotic formulas against converged numerics; run validation/asymptotics.sh.
add_executable(setae_asymptotics asymptotics.c)
target_link_libraries(setae_asymptotics PRIVATE setae)
if(COMMAND setae_warnings)
  setae_warnings(setae_asymptotics)
endif()
