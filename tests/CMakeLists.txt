# One executable per unit; labels: unit, validation, cli.
function(setae_test name label)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE setae)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src/lib)
  setae_warnings(${name})
  # every test gets the shipped scenes' folder (those that sweep them use it)
  add_test(NAME ${name} COMMAND ${name} ${PROJECT_SOURCE_DIR}/models)
  set_tests_properties(${name} PROPERTIES LABELS ${label})
endfunction()

file(GLOB SETAE_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(src ${SETAE_UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  if(name MATCHES "^test_validation_")
    setae_test(${name} validation)
  else()
    setae_test(${name} unit)
  endif()
endforeach()

# a hang (a NaN that reaches SUNDIALS' root loop) must fail, not stall CI
set_tests_properties(test_fault_injection PROPERTIES TIMEOUT 120)

# The command line: help, a good run, bad input (one-line errors, exit 2, no CSV left behind).
add_test(NAME cli_behaviour
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:setae_cli>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_behaviour PROPERTIES LABELS unit)

# The command line's data safety: no shell, all outputs or none, no special file or input replaced,
# every material of compare kept under its own name.
add_test(NAME cli_safety
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_safety.sh $<TARGET_FILE:setae_cli>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_safety PROPERTIES LABELS unit)

# the discrete engine's recurrence checks itself against closed forms and against IDA
set_tests_properties(test_discrete_recurrence PROPERTIES LABELS validation)

# The command line on a discrete pillar array: the history, the summary, the pillar snapshots and
# their force map, and the one-line refusals of the other engine's options.
add_test(NAME cli_discrete
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_discrete.sh $<TARGET_FILE:setae_cli>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_discrete PROPERTIES LABELS unit TIMEOUT 300)

# 'setae material fit': the shipped DMA example, units, and the one-line refusals of bad data.
add_test(NAME cli_material_fit
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_material_fit.sh $<TARGET_FILE:setae_cli>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_material_fit PROPERTIES LABELS unit)

# setae run --summary-only (issue 12): the summary of a run with rows, and no CSV.
add_test(NAME cli_summary_only
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_summary_only.sh $<TARGET_FILE:setae_cli>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_summary_only PROPERTIES LABELS unit)
