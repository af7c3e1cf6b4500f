# SetaeInstall.cmake: what `cmake --install` puts where (included by the top CMakeLists.txt).
#   include/setae/*.h                     the public headers (version.h generated)
#   lib/libsetae.so.0.1.0, .so.0, .so     the shared library (soname libsetae.so.0)
#   lib/libsetae.a                        the static library
#   bin/setae                             the command line
#   lib/cmake/setae/setaeConfig.cmake     find_package(setae): targets setae::setae (shared)
#                                         and setae::setae_static
#   lib/pkgconfig/setae.pc                pkg-config setae (--static for libsetae.a)
include(CMakePackageConfigHelpers)

# The soname follows the major version: SOVERSION = PROJECT_VERSION_MAJOR = 0, the file is
# libsetae.so.0.1.0. A release that breaks the ABI bumps the major version and so the soname;
# one that only adds keeps it (see CHANGELOG.md, "Versioning").
set_target_properties(setae_shared PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME setae
  LINK_DEPENDS ${PROJECT_SOURCE_DIR}/cmake/libsetae.map)
target_link_options(setae_shared PRIVATE
                    -Wl,--version-script=${PROJECT_SOURCE_DIR}/cmake/libsetae.map)
set_target_properties(setae PROPERTIES EXPORT_NAME setae_static)
# The fuzz build instruments the static library only and installs nothing: no shared one there.
if(SETAE_FUZZ)
  set_target_properties(setae_shared PROPERTIES EXCLUDE_FROM_ALL ON)
endif()

# A sanitizer build's library needs the sanitizer runtime in every program that links it.
set(SETAE_PC_SANITIZE "")
if(SETAE_SANITIZE)
  foreach(t setae setae_shared)
    target_link_options(${t} INTERFACE $<INSTALL_INTERFACE:-fsanitize=address,undefined>)
  endforeach()
  set(SETAE_PC_SANITIZE " -fsanitize=address,undefined")
endif()

set(SETAE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/setae)
install(TARGETS setae_shared setae EXPORT setaeTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS setae_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/setae ${PROJECT_BINARY_DIR}/include/setae
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(EXPORT setaeTargets NAMESPACE setae:: DESTINATION ${SETAE_CMAKE_DIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/setaeConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/setaeConfig.cmake
                              INSTALL_DESTINATION ${SETAE_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/setaeConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/setaeConfig.cmake ${PROJECT_BINARY_DIR}/setaeConfigVersion.cmake
        DESTINATION ${SETAE_CMAKE_DIR})

# setae.pc, relocatable: the prefix is found from the .pc file's own place (${pcfiledir}), so
# `cmake --install --prefix DIR` gives a working file under any DIR.
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  set(SETAE_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
  set(SETAE_PC_LIBDIR "${CMAKE_INSTALL_LIBDIR}")
else()
  set(SETAE_PC_PREFIX "\${pcfiledir}")
  string(REPLACE "/" ";" _setae_parts "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
  foreach(_p IN LISTS _setae_parts)
    if(NOT _p STREQUAL "" AND NOT _p STREQUAL ".")
      string(APPEND SETAE_PC_PREFIX "/..")
    endif()
  endforeach()
  set(SETAE_PC_LIBDIR "\${prefix}/${CMAKE_INSTALL_LIBDIR}")
endif()
if(IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
  set(SETAE_PC_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}")
else()
  set(SETAE_PC_INCLUDEDIR "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
endif()
# what a static link needs beyond the Requires.private packages (SUNDIALS has no .pc files)
set(SETAE_PC_LIBS_PRIVATE "")
foreach(c IN LISTS SETAE_SUNDIALS_COMPONENTS)
  string(APPEND SETAE_PC_LIBS_PRIVATE " -lsundials_${c}")
endforeach()
string(APPEND SETAE_PC_LIBS_PRIVATE " -lfftw3_threads -pthread -lm")
configure_file(${PROJECT_SOURCE_DIR}/setae.pc.in ${PROJECT_BINARY_DIR}/setae.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/setae.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
