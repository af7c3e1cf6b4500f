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

# 'setae fit': a Q(t) fit with its figure and fitted scene, a joint Q(delta) fit of two speeds,
# the one-line refusals and a failed fit that writes nothing.
add_test(NAME cli_fit
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_fit.sh $<TARGET_FILE:setae_cli>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_fit PROPERTIES LABELS unit)
# 'setae run --format json' parsed by jq: one object, the text summary's keys in order, the same
# values (nan <-> null); --help and --version.
add_test(NAME cli_json
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_json.sh $<TARGET_FILE:setae_cli>
                 ${PROJECT_SOURCE_DIR} ${PROJECT_VERSION})
set_tests_properties(cli_json PROPERTIES LABELS unit)

# setae as a dependency: cmake --install into a scratch prefix, then tests/consumer built against
# the installed tree with find_package(setae) (shared and static) and with pkg-config (shared and
# --static), each run on a shipped scene against closed forms. (Not in the fuzz build, whose
# static library carries libFuzzer's instrumentation.)
if(NOT SETAE_FUZZ)
  add_test(NAME cli_install
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_install.sh ${CMAKE_COMMAND}
                   ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_C_COMPILER}
                   ${PKG_CONFIG_EXECUTABLE} ${PROJECT_VERSION})
  set_tests_properties(cli_install PROPERTIES LABELS unit TIMEOUT 300)
endif()
# 'setae sweep': the map and its figure, bad input (one line, exit 2, no map), the 1e7-point
# guard, and SIGINT (a whole map of the finished points marked partial, or none).
add_test(NAME cli_sweep
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_sweep.sh $<TARGET_FILE:setae_cli>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_sweep PROPERTIES LABELS unit TIMEOUT 120)
# 'setae formulas': the paper's closed forms with verdicts, JSON (jq), no-formula scenes, bad input.
add_test(NAME cli_formulas
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_formulas.sh $<TARGET_FILE:setae_cli>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_formulas PROPERTIES LABELS unit)
# setae run --summary-only (issue 12): the summary of a run with rows, and no CSV.
add_test(NAME cli_summary_only
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_summary_only.sh $<TARGET_FILE:setae_cli>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_summary_only PROPERTIES LABELS unit)

# Signals at output time (run, compare, fit, material fit, sweep held by a slow fake gnuplot):
# nothing left behind, gnuplot killed; a full disk (tmpfs, where it can be mounted) named as such.
add_test(NAME cli_signals
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_signals.sh $<TARGET_FILE:setae_cli>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_signals PROPERTIES LABELS unit TIMEOUT 120)

# issue 20: 'setae fit' on discrete scenes and summary curves (--x, --y): known parameters
# recovered from another start, the one-line refusals (unknown keys, bad rows, a run above a
# minute).
add_test(NAME cli_fit_arrays
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_fit_arrays.sh $<TARGET_FILE:setae_cli>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_fit_arrays PROPERTIES LABELS validation)
# [adhesion] strength from the command line (issue 20): summary keys, the pillars' strength
# column, a seed sweep identical on 1 and 2 threads, bad input.
add_test(NAME cli_strength
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_strength.sh $<TARGET_FILE:setae_cli>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_strength PROPERTIES LABELS unit)
# setae run --avalanches-out (issue 20): rows against the summary and the history, the PNG, the
# refusals and a SIGINT while the PNG is drawn
add_test(NAME cli_avalanches
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_avalanches.sh $<TARGET_FILE:setae_cli>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_avalanches PROPERTIES LABELS unit TIMEOUT 120)
# issue 21: units in the CSV headers, the summaries and compare's chart; [material] file = ...
add_test(NAME cli_units
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_units.sh $<TARGET_FILE:setae_cli>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_units PROPERTIES LABELS unit)

# issue 21: GNU conventions (--opt=VALUE, -o, '-', setae help COMMAND) and one JSON style
add_test(NAME cli_gnu
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_gnu.sh $<TARGET_FILE:setae_cli>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_gnu PROPERTIES LABELS unit TIMEOUT 120)

# issue 21 (figures): --plot's format by extension, bad extensions refused, the partial sweep map,
# units on the axes, the fit's estimates +- se, pages of the pillar map
add_test(NAME cli_figures
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_figures.sh $<TARGET_FILE:setae_cli>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_figures PROPERTIES LABELS unit TIMEOUT 120)

# issue 21: 'setae fit' on 'setae run''s own CSV (units in the header, every column), recovering
# the scene's own inputs; no duplicate rows, detached and hold phases.
add_test(NAME cli_roundtrip
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_roundtrip.sh $<TARGET_FILE:setae_cli>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_roundtrip PROPERTIES LABELS unit)

# issue 21: a fit on systematic residuals is a misfit (status, runs_z, lag1_autocorr, exit 4),
# the sign-flipped curve named, chi2_dof only with sigma, the figure of a failed fit drawn.
add_test(NAME cli_fit_misfit
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_fit_misfit.sh $<TARGET_FILE:setae_cli>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_fit_misfit PROPERTIES LABELS unit)

# issue 21: every key that run (both engines, every method), fit, material fit, sweep, compare and
# formulas print is in docs/summary-keys.md, and every documented key still exists
add_test(NAME cli_summary_keys
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_summary_keys.sh $<TARGET_FILE:setae_cli>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_summary_keys PROPERTIES LABELS unit TIMEOUT 300)
# issue 21: the scripts of examples/, each with the build's program in SETAE
foreach(ex 01_first_run 02_material_file_units 03_material_fit 04_fit_curve 05_sweep_heatmap
           06_compare 07_formulas 08_discrete_pillars 09_filippov2024)
  add_test(NAME example_${ex}
           COMMAND ${CMAKE_COMMAND} -E env SETAE=$<TARGET_FILE:setae_cli>
                   bash ${PROJECT_SOURCE_DIR}/examples/${ex}.sh)
  set_tests_properties(example_${ex} PROPERTIES LABELS unit TIMEOUT 120)
endforeach()

# issue 21: 'setae sweep' over foundation.spacing, punch.R and foundation.E_inf (material file)
add_test(NAME cli_sweep_keys
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_sweep_keys.sh $<TARGET_FILE:setae_cli>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_sweep_keys PROPERTIES LABELS unit)

# issue 22: cyclic protocols: --cycles-out and its PNG, --steady-state, the refusals of bad input
add_test(NAME cli_cycles
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_cycles.sh $<TARGET_FILE:setae_cli>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_cycles PROPERTIES LABELS unit TIMEOUT 120)

# issue 21: every relative link (file and #anchor) of README.md, docs/*.md, examples/README.md and
# validation/README.md resolves
add_test(NAME docs_links
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs_links.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_links PROPERTIES LABELS unit)

# issue 23: the Python binding (python/setae) by pytest (tests/python/run_pytest.py; skipped with
# a message, exit 77, when pytest, cffi or numpy is missing). The interpreter: SETAE_PYTHON, or
# the first of Python3's and /usr/bin/python3 that has cffi and numpy (Debian's packages).
if(NOT SETAE_FUZZ)
  set(SETAE_PYTHON "" CACHE FILEPATH "python3 for the binding's tests (empty: found)")
  set(SETAE_PYTHON_EXE "${SETAE_PYTHON}")
  if(NOT SETAE_PYTHON_EXE)
    find_package(Python3 COMPONENTS Interpreter QUIET)
    foreach(_py ${Python3_EXECUTABLE} /usr/bin/python3)
      execute_process(COMMAND ${_py} -c "import cffi, numpy" RESULT_VARIABLE _rc
                      OUTPUT_QUIET ERROR_QUIET)
      if(_rc EQUAL 0)
        set(SETAE_PYTHON_EXE ${_py})
        break()
      endif()
    endforeach()
  endif()
  # a stand-in libsetae.so.1 (another soname major) for the ImportError test
  add_library(setae_fake_abi SHARED ${CMAKE_CURRENT_SOURCE_DIR}/python/fake_libsetae.c)
  set_target_properties(setae_fake_abi PROPERTIES OUTPUT_NAME setae VERSION 1.0.0 SOVERSION 1
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fake_abi)
  # the compiler's struct layouts, against the binding's cdef
  add_executable(setae_abi_layout ${CMAKE_CURRENT_SOURCE_DIR}/python/abi_layout.c)
  target_link_libraries(setae_abi_layout PRIVATE setae)
  setae_warnings(setae_abi_layout)
  set(_py_env SETAE_LIBRARY=$<TARGET_FILE:setae_shared> SETAE_CLI=$<TARGET_FILE:setae_cli>
              SETAE_ABI_LAYOUT=$<TARGET_FILE:setae_abi_layout>
              SETAE_FAKE_LIBRARY=$<TARGET_FILE:setae_fake_abi> SETAE_SRC=${PROJECT_SOURCE_DIR}
              SETAE_EXPECT_VERSION=${PROJECT_VERSION} PYTHONDONTWRITEBYTECODE=1
              MPLBACKEND=Agg)
  if(SETAE_SANITIZE)
    # the instrumented library needs the sanitizer runtimes first in a python3 that has none;
    # Python's own allocations are not the library's, so no leak check there
    execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libasan.so
                    OUTPUT_VARIABLE _asan OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libubsan.so
                    OUTPUT_VARIABLE _ubsan OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND _py_env "LD_PRELOAD=${_asan}:${_ubsan}" SETAE_SANITIZED=1
         ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1)
  endif()
  if(SETAE_PYTHON_EXE)
    add_test(NAME python_binding
             COMMAND ${CMAKE_COMMAND} -E env ${_py_env}
                     ${SETAE_PYTHON_EXE} ${CMAKE_CURRENT_SOURCE_DIR}/python/run_pytest.py)
  else()
    add_test(NAME python_binding
             COMMAND sh -c "echo 'SKIPPED: no python3 with cffi and numpy (python3-cffi, python3-numpy; .ci/deps.sh installs them); set SETAE_PYTHON'; exit 77")
  endif()
  set_tests_properties(python_binding PROPERTIES LABELS unit TIMEOUT 300 SKIP_RETURN_CODE 77)
  # examples/python/param_study.py: a sweep and a figure (Agg); skipped (77) without matplotlib
  if(SETAE_PYTHON_EXE)
    add_test(NAME example_python_param_study
             COMMAND ${CMAKE_COMMAND} -E env ${_py_env} PYTHONPATH=${PROJECT_SOURCE_DIR}/python
                     ${SETAE_PYTHON_EXE} ${PROJECT_SOURCE_DIR}/examples/python/param_study.py
                     ${CMAKE_CURRENT_BINARY_DIR}/param_study.png)
    set_tests_properties(example_python_param_study PROPERTIES LABELS unit TIMEOUT 120
                         SKIP_RETURN_CODE 77)
  endif()
  # the installed package: cli_install.sh imports setae from the installed prefix with it
  set(_install_env "SETAE_TEST_PYTHON=${SETAE_PYTHON_EXE}")
  if(SETAE_SANITIZE)
    list(APPEND _install_env "SETAE_TEST_PYTHON_PRELOAD=${_asan}:${_ubsan}")
  endif()
  set_tests_properties(cli_install PROPERTIES ENVIRONMENT "${_install_env}")
endif()
