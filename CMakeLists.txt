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

find_package(SUNDIALS 6.4 REQUIRED CONFIG)
find_package(GSL REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_library(MATH_LIBRARY m)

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

file(GLOB_RECURSE SETAE_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/lib/*.c)
add_library(setae ${SETAE_LIB_SOURCES})
target_include_directories(setae PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/lib)
target_link_libraries(setae PUBLIC SUNDIALS::ida_shared SUNDIALS::cvode_shared
                      SUNDIALS::nvecserial_shared
                      SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
                      SUNDIALS::sunlinsolpcg_shared
                      GSL::gsl PkgConfig::INIH PkgConfig::FFTW3 ${MATH_LIBRARY})
setae_warnings(setae)

file(GLOB SETAE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.c)
add_executable(setae_cli ${SETAE_CLI_SOURCES})
set_target_properties(setae_cli PROPERTIES OUTPUT_NAME setae)
target_link_libraries(setae_cli PRIVATE setae)
setae_warnings(setae_cli)

# --- cJSON for 'setae formulas --format json' (issue 13; the integrator unifies this block with
# the one of 'setae run --format json') ---
pkg_check_modules(CJSON_FORMULAS REQUIRED IMPORTED_TARGET libcjson)
target_link_libraries(setae_cli PRIVATE PkgConfig::CJSON_FORMULAS)
# --- end cJSON (issue 13) ---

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
