# setae: viscoelastic adhesive contact of fibrillar surfaces (library, CLI, tests, validation).
cmake_minimum_required(VERSION 3.18)
project(setae VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(SETAE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SETAE_WERROR "Treat warnings as errors" OFF)
option(SETAE_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; instruments the library)" OFF)
option(SETAE_MPI "Build the setae program with MPI (OpenMPI): 'mpirun -n K setae sweep ...' hands the points out to the ranks" OFF)

find_package(SUNDIALS 6.4 REQUIRED CONFIG)
find_package(GSL REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
find_library(MATH_LIBRARY m)
include(GNUInstallDirs)
# setae sweep: worker threads, and FFTW's planner made thread-safe (libfftw3_threads, in
# libfftw3-dev)
find_package(Threads REQUIRED)
find_library(FFTW3_THREADS_LIBRARY fftw3_threads REQUIRED)

# Warning flags, set once.
function(setae_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -pedantic -Wshadow
                         -Wstrict-prototypes -Wmissing-prototypes -Wconversion
                         -Wno-sign-conversion)
  if(SETAE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

if(SETAE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# include/setae/version.h from the project version
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/cmake/version.h.in
               ${PROJECT_BINARY_DIR}/include/setae/version.h @ONLY)

# libsetae from one compilation of the sources (position-independent objects): the static
# library `setae` (the CLI, the tests, the fuzz targets and the benchmarks link it, and may use
# its private symbols such as the fault hooks of src/lib/util/fault.h) and the shared library
# `setae_shared`; both are installed as libsetae (cmake/SetaeInstall.cmake).
set(SETAE_SUNDIALS_COMPONENTS ida cvode kinsol nvecserial sunmatrixdense sunlinsoldense sunlinsolpcg
                               sunlinsolspgmr)
list(TRANSFORM SETAE_SUNDIALS_COMPONENTS PREPEND SUNDIALS:: OUTPUT_VARIABLE SETAE_SUNDIALS_TARGETS)
list(TRANSFORM SETAE_SUNDIALS_TARGETS APPEND _shared)
set(SETAE_DEPENDENCIES ${SETAE_SUNDIALS_TARGETS} GSL::gsl PkgConfig::INIH PkgConfig::FFTW3
                       PkgConfig::CJSON ${FFTW3_THREADS_LIBRARY} Threads::Threads)
if(MATH_LIBRARY)
  list(APPEND SETAE_DEPENDENCIES m)
endif()
file(GLOB_RECURSE SETAE_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/lib/*.c)
set(SETAE_INCLUDE_DIRS $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                       $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>)
add_library(setae_objects OBJECT ${SETAE_LIB_SOURCES})
set_target_properties(setae_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(setae_objects PUBLIC ${SETAE_INCLUDE_DIRS}
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/lib)
target_link_libraries(setae_objects PRIVATE ${SETAE_DEPENDENCIES}) # their include directories
setae_warnings(setae_objects)
function(setae_library target type scope)
  add_library(${target} ${type} $<TARGET_OBJECTS:setae_objects>)
  target_include_directories(${target}
    PUBLIC ${SETAE_INCLUDE_DIRS} $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} ${scope} ${SETAE_DEPENDENCIES})
  set_target_properties(${target} PROPERTIES OUTPUT_NAME setae)
endfunction()
setae_library(setae STATIC PUBLIC)
# The public headers include none of the dependencies' headers: the shared library links them
# privately (a program that uses libsetae.so links libsetae only).
setae_library(setae_shared SHARED PRIVATE)

file(GLOB SETAE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.c)
add_executable(setae_cli ${SETAE_CLI_SOURCES})
set_target_properties(setae_cli PROPERTIES OUTPUT_NAME setae)
target_link_libraries(setae_cli PRIVATE setae)
setae_warnings(setae_cli)
if(SETAE_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
  target_link_libraries(setae_cli PRIVATE MPI::MPI_C)
  target_compile_definitions(setae_cli PRIVATE SETAE_HAVE_MPI)
endif()

# 'setae formulas --format json' writes its nested object with cJSON directly
target_link_libraries(setae_cli PRIVATE PkgConfig::CJSON)

# The man page setae.1, generated from the program's help text by help2man (Debian's help2man
# package) at build time and installed as share/man/man1/setae.1; without help2man the build
# goes on without it.
find_program(HELP2MAN_EXECUTABLE help2man)
if(HELP2MAN_EXECUTABLE)
  add_custom_command(
    OUTPUT ${PROJECT_BINARY_DIR}/setae.1
    COMMAND ${CMAKE_COMMAND} -DSETAE=$<TARGET_FILE:setae_cli> -DHELP2MAN=${HELP2MAN_EXECUTABLE}
            -DOUT=${PROJECT_BINARY_DIR}/setae.1 -DINC=${PROJECT_BINARY_DIR}/setae.1.inc
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/SetaeMan.cmake
    DEPENDS setae_cli ${CMAKE_CURRENT_SOURCE_DIR}/cmake/SetaeMan.cmake
    COMMENT "Generating the man page setae.1 (help2man)")
  add_custom_target(setae_man ALL DEPENDS ${PROJECT_BINARY_DIR}/setae.1)
  install(FILES ${PROJECT_BINARY_DIR}/setae.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(STATUS "help2man not found: the man page setae.1 is skipped (.ci/deps.sh installs it)")
endif()

enable_testing()
add_subdirectory(tests)
if(SETAE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Validation programs (not tests): asymptotic formulas, benchmarks.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/validation/CMakeLists.txt)
  add_subdirectory(validation)
endif()
add_subdirectory(validation/bench)

# Installation: headers, libsetae (shared and static), the CLI, setaeConfig.cmake, setae.pc.
include(cmake/SetaeInstall.cmake)

# issue 23: the Python package python/setae (cffi in ABI mode over libsetae.so, no compiled
# extension), installed into PREFIX/${SETAE_PYTHON_DIR}/setae (default lib/python3/dist-packages,
# which Debian's python3 searches for the prefix /usr; for another prefix set
# PYTHONPATH=PREFIX/lib/python3/dist-packages). setae/_config.py records the installed
# libsetae.so.MAJOR relative to the package, so a moved prefix keeps working.
if(NOT SETAE_FUZZ)
  set(SETAE_PYTHON_DIR "lib/python3/dist-packages" CACHE STRING
      "where cmake --install puts the Python package setae (relative to the prefix, or absolute)")
  set(_setae_py_lib "${CMAKE_INSTALL_LIBDIR}/libsetae.so.${PROJECT_VERSION_MAJOR}")
  if(IS_ABSOLUTE "${SETAE_PYTHON_DIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
    set(SETAE_PYTHON_LIBRARY "${CMAKE_INSTALL_FULL_LIBDIR}/libsetae.so.${PROJECT_VERSION_MAJOR}")
  else()
    file(RELATIVE_PATH SETAE_PYTHON_LIBRARY "/prefix/${SETAE_PYTHON_DIR}/setae"
         "/prefix/${_setae_py_lib}")
  endif()
  configure_file(${PROJECT_SOURCE_DIR}/python/setae/_config.py.in
                 ${PROJECT_BINARY_DIR}/python/setae/_config.py @ONLY)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/python/setae DESTINATION ${SETAE_PYTHON_DIR}
          FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
  install(FILES ${PROJECT_BINARY_DIR}/python/setae/_config.py
          DESTINATION ${SETAE_PYTHON_DIR}/setae)
endif()
