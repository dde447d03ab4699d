# SPDX-License-Identifier: Apache-2.0
# What `cmake --install` puts under the prefix, and the Debian packages CPack
# makes of it (`cpack -G DEB` in the build folder; packaging/README.md):
#   libsemap-dev   the public headers (include/semap/...), the static
#                  libraries and semapConfig.cmake (targets semap::core,
#                  semap::incremental, semap::rules, semap::dds, ...)
#   libsemap       the run-time part: the example scenes (share/semap) and
#                  the Debian libraries semap's code calls at run time
#   semap          the programs semap and semapd
#   python3-semap  the Python module (python/)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(semap_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/semap)
set(semap_include_dir ${CMAKE_INSTALL_INCLUDEDIR}/semap)

# The libraries, exported as semap::<name>. semap_incremental_bvh and
# semap_dds_types are parts the others link.
set(semap_exported
  semap_core=core
  semap_incremental_bvh=incremental_bvh
  semap_incremental=incremental
  semap_rules=rules
  semap_semantic_map=semantic_map
  semap_store=store
  semap_maps=maps)
set(SEMAP_EXPORT_DDS 0)
if(TARGET semap_dds)
  list(APPEND semap_exported semap_dds_types=dds_types semap_dds=dds)
  set(SEMAP_EXPORT_DDS 1)
endif()
set(semap_targets)
foreach(entry IN LISTS semap_exported)
  string(REPLACE "=" ";" parts ${entry})
  list(GET parts 0 target)
  list(GET parts 1 name)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  list(APPEND semap_targets ${target})
endforeach()
install(TARGETS ${semap_targets} EXPORT semapTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
  INCLUDES DESTINATION ${semap_include_dir})
install(EXPORT semapTargets NAMESPACE semap:: DESTINATION ${semap_cmake_dir}
  COMPONENT dev)

# Public headers, as the sources include them ("core/world/world.h").
# Internal ones (*_internal.h) and dds/viz.h (which includes Cyclone
# through dds/dds_internal.h) stay out; scripts/check_includes.cmake checks
# the installed tree (tests/install/).
set(semap_header_dirs core incremental rules store maps)
if(TARGET semap_dds)
  list(APPEND semap_header_dirs dds)
endif()
foreach(dir IN LISTS semap_header_dirs)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir} DESTINATION ${semap_include_dir}
    COMPONENT dev
    FILES_MATCHING PATTERN "*.h"
    PATTERN "*_internal.h" EXCLUDE
    PATTERN "viz.h" EXCLUDE
    PATTERN "idl" EXCLUDE)
endforeach()

configure_package_config_file(semapConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/semapConfig.cmake
  INSTALL_DESTINATION ${semap_cmake_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/semapConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/semapConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/semapConfigVersion.cmake
  DESTINATION ${semap_cmake_dir} COMPONENT dev)

# The programs.
install(TARGETS semap RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  COMPONENT programs)
if(TARGET semapd)
  install(TARGETS semapd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
    COMPONENT programs)
endif()

# The example scenes and update streams (self-contained files).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/office
  DESTINATION ${CMAKE_INSTALL_DATADIR}/semap/examples COMPONENT runtime
  FILES_MATCHING PATTERN "*.yaml" PATTERN "*.jsonl" PATTERN "README.md")
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/README.md
  DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime RENAME README.packages.md)

# ---- Debian packages (CPack DEB) ---------------------------------------------
set(CPACK_PACKAGE_NAME semap)
set(CPACK_PACKAGE_VENDOR "semap")
set(CPACK_PACKAGE_CONTACT "semap maintainers <semap@localhost>")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
# Each component's description starts with its summary line.
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime dev programs python)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "https://semap.dev")
set(CPACK_DEBIAN_ENABLE_COMPONENT_DEPENDS OFF)
# The programs' and the module's library dependencies come from
# dpkg-shlibdeps.
set(CPACK_DEBIAN_PROGRAMS_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PYTHON_PACKAGE_SHLIBDEPS ON)

set(semap_deb_version "${PROJECT_VERSION}")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME libsemap)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_ARCHITECTURE all)
# The run-time libraries of semap's code on Debian 12 (what the static
# libraries call into, as linked through libsemap-dev).
set(CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS
  "libfcl0.7, libccd2, libyaml-cpp0.7, liburdfdom-model3.0, libassimp5, libgeographiclib23, libsqlite3-0, libgmp10, libmpfr6, libstdc++6")
if(SEMAP_EXPORT_DDS)
  string(APPEND CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS ", libddsc0debian")
endif()
set(CPACK_COMPONENT_RUNTIME_DESCRIPTION
  "semap: run-time part (example scenes, library dependencies)
semap keeps the qualitative spatial relations of a robot's semantic map
(is-on, is-in, near, left-of, RCC8, ...) true while the world moves.

semap's libraries are static archives, shipped in libsemap-dev: the C++20
API has no stable ABI yet, so no program loads a shared libsemap. This
package is what semap's code needs at run time wherever it is linked (the
semap programs, python3-semap, your own programs): the Debian libraries it
calls (FCL, yaml-cpp, urdfdom, assimp, GeographicLib, SQLite, Cyclone
DDS), and the example scenes under /usr/share/semap/examples.")

set(CPACK_DEBIAN_DEV_PACKAGE_NAME libsemap-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
# Static libraries: their private dependencies must be there to link.
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS
  "libsemap (= ${semap_deb_version}), cmake (>= 3.25), libeigen3-dev, libcgal-dev, libfcl-dev, libccd-dev, liburdfdom-dev, libboost-dev, libyaml-cpp-dev, nlohmann-json3-dev, libassimp-dev, libgeographiclib-dev, libsqlite3-dev")
if(SEMAP_EXPORT_DDS)
  string(APPEND CPACK_DEBIAN_DEV_PACKAGE_DEPENDS ", cyclonedds-dev")
endif()
set(CPACK_COMPONENT_DEV_DESCRIPTION
  "semap: C++ headers, static libraries and CMake package
The public headers (include/semap), the static libraries and
semapConfig.cmake: find_package(semap) gives the targets semap::core,
semap::incremental, semap::rules, semap::semantic_map, semap::store,
semap::maps and semap::dds. The libraries' private dependencies are found
by the config file, so this package depends on their -dev packages.")

set(CPACK_DEBIAN_PROGRAMS_PACKAGE_NAME semap)
set(CPACK_DEBIAN_PROGRAMS_PACKAGE_DEPENDS "libsemap (= ${semap_deb_version})")
set(CPACK_COMPONENT_PROGRAMS_DESCRIPTION
  "semap: the semap and semapd programs
semap (check, ground, query, replay, why, export, render, inventory,
navmap, history, facts) and semapd, the DDS daemon.")

set(CPACK_DEBIAN_PYTHON_PACKAGE_NAME python3-semap)
set(CPACK_DEBIAN_PYTHON_PACKAGE_SECTION python)
set(CPACK_DEBIAN_PYTHON_PACKAGE_DEPENDS
  "libsemap (= ${semap_deb_version}), python3 (>= 3.11), python3 (<< 3.12)")
set(CPACK_COMPONENT_PYTHON_DESCRIPTION
  "semap: Python 3 module
import semap: load a scene, one-shot queries with the options of
`semap query`, and the maintained map (apply update batches, read the
change stream, the facts and `why`), in plain Python types.")

include(CPack)
