cmake_minimum_required(VERSION 3.16)
project(geoslew VERSION 0.1.0 LANGUAGES C)

# geoslew as the top-level project builds the example and the shared library too; inside a
# parent project (add_subdirectory / FetchContent) only the static library geoslew::geoslew.
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  set(GS_TOP_LEVEL ON)
else()
  set(GS_TOP_LEVEL OFF)
endif()

# Release unless told otherwise (a plain `cmake -S . -B build` would be unoptimised).
get_property(GS_MULTI_CONFIG GLOBAL PROPERTY GENERATOR_IS_MULTI_CONFIG)
if(GS_TOP_LEVEL AND NOT GS_MULTI_CONFIG AND NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (default Release)" FORCE)
  set_property(CACHE CMAKE_BUILD_TYPE PROPERTY STRINGS Debug Release RelWithDebInfo MinSizeRel)
endif()

option(GS_REAL_DOUBLE "Build with double-precision gs_real_t (error studies)" OFF)
option(GS_SOFT_KERNELS "Use the integer kernels of cores without an FPU in a float32 build (automatic for ARM without an FPU)" OFF)
option(GS_FSW_ASYM "Flight module: fly the asymmetric natural-motion family (plan_asym.h; off: GS_ERR_CONFIG, fsw.h)" ON)
option(GS_FSW_EIGEN "Flight module: fly the eigen-axis controller GS_FSW_CTRL_EIGEN (off: GS_ERR_CONFIG, fsw.h)" ON)
option(GS_FSW_OPTIMAL "Flight module: fly the optimal execution of natural motion GS_FSW_EXEC_OPTIMAL (burn.h; off: GS_ERR_CONFIG, fsw.h)" ON)
option(GS_FSW_QF_RATE_LIMIT "Flight module: saturation-aware quaternion feedback to a spin state, gs_fsw_cfg_t.w_lim_qf (off: GS_ERR_CONFIG, fsw.h)" ON)
option(GS_BUILD_SHARED "Also build the shared library (host only)" ${GS_TOP_LEVEL})
option(GS_BUILD_EXAMPLE "Build tools/example.c as gs_example (host only)" ${GS_TOP_LEVEL})
option(GS_INSTALL "Generate the install rules (headers, libraries, CMake package, geoslew.pc)" ${GS_TOP_LEVEL})

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

include(GNUInstallDirs)
include(CheckCSourceCompiles)

# The kernel choice, recorded in geoslew/config.h: the integer kernels for float32 builds
# on ARM cores without an FPU (no __ARM_FP with the toolchain's CPU flags) or on request.
check_c_source_compiles("
#if !defined(__ARM_ARCH) || defined(__ARM_FP)
#error has an FPU (or is not ARM)
#endif
int gs_probe(void);
int gs_probe(void) { return 0; }
" GS_TARGET_ARM_NO_FPU)
if(GS_REAL_DOUBLE)
  set(GS_CONFIG_REAL_DOUBLE 1)
  set(GS_CONFIG_FIXED_KERNELS 0)
else()
  set(GS_CONFIG_REAL_DOUBLE 0)
  if(GS_SOFT_KERNELS OR GS_TARGET_ARM_NO_FPU)
    set(GS_CONFIG_FIXED_KERNELS 1)
  else()
    set(GS_CONFIG_FIXED_KERNELS 0)
  endif()
endif()
# the flight-module features, recorded in geoslew/config.h as 0/1
if(GS_FSW_ASYM)
  set(GS_CONFIG_FSW_ASYM 1)
else()
  set(GS_CONFIG_FSW_ASYM 0)
endif()
if(GS_FSW_EIGEN)
  set(GS_CONFIG_FSW_EIGEN 1)
else()
  set(GS_CONFIG_FSW_EIGEN 0)
endif()
if(GS_FSW_OPTIMAL)
  set(GS_CONFIG_FSW_OPTIMAL 1)
else()
  set(GS_CONFIG_FSW_OPTIMAL 0)
endif()
if(GS_FSW_QF_RATE_LIMIT)
  set(GS_CONFIG_FSW_QF_RATE_LIMIT 1)
else()
  set(GS_CONFIG_FSW_QF_RATE_LIMIT 0)
endif()
set(GS_GENERATED_INCLUDE ${CMAKE_CURRENT_BINARY_DIR}/include)
configure_file(cmake/geoslew_config.h.in ${GS_GENERATED_INCLUDE}/geoslew/config.h @ONLY)

file(GLOB GS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/csrc/*.c)
set(GS_WARNINGS -Wall -Wextra -Wconversion -Wdouble-promotion -Wshadow -Wstrict-prototypes -Werror)

function(gs_configure target)
  target_include_directories(${target}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
           $<BUILD_INTERFACE:${GS_GENERATED_INCLUDE}>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/csrc)
  target_compile_options(${target} PRIVATE ${GS_WARNINGS})
endfunction()

add_library(geoslew_static STATIC ${GS_SOURCES})
set_target_properties(geoslew_static PROPERTIES OUTPUT_NAME geoslew EXPORT_NAME geoslew)
gs_configure(geoslew_static)
if(NOT CMAKE_CROSSCOMPILING)
  target_link_libraries(geoslew_static PUBLIC m)
endif()
add_library(geoslew::geoslew ALIAS geoslew_static)
set(GS_INSTALL_TARGETS geoslew_static)

if(GS_BUILD_SHARED AND NOT CMAKE_CROSSCOMPILING)
  add_library(geoslew_shared SHARED ${GS_SOURCES})
  set_target_properties(geoslew_shared PROPERTIES OUTPUT_NAME geoslew EXPORT_NAME geoslew_shared
                        POSITION_INDEPENDENT_CODE ON VERSION ${PROJECT_VERSION}
                        SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  gs_configure(geoslew_shared)
  target_link_libraries(geoslew_shared PUBLIC m)
  add_library(geoslew::geoslew_shared ALIAS geoslew_shared)
  list(APPEND GS_INSTALL_TARGETS geoslew_shared)
endif()

if(GS_BUILD_EXAMPLE AND NOT CMAKE_CROSSCOMPILING)
  add_executable(gs_example tools/example.c)
  target_link_libraries(gs_example PRIVATE geoslew::geoslew)
  target_compile_options(gs_example PRIVATE ${GS_WARNINGS})
endif()

if(GS_INSTALL)
  include(CMakePackageConfigHelpers)
  set(GS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/geoslew)
  install(DIRECTORY include/geoslew DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
  install(FILES ${GS_GENERATED_INCLUDE}/geoslew/config.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/geoslew)
  install(TARGETS ${GS_INSTALL_TARGETS} EXPORT geoslewTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT geoslewTargets NAMESPACE geoslew:: DESTINATION ${GS_CMAKE_DIR})
  configure_package_config_file(cmake/geoslewConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/geoslewConfig.cmake
                                INSTALL_DESTINATION ${GS_CMAKE_DIR})
  # 0.x: a minor version may change the API; the same major.minor is compatible.
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/geoslewConfigVersion.cmake
                                   VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/geoslewConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/geoslewConfigVersion.cmake
          DESTINATION ${GS_CMAKE_DIR})
  if(CMAKE_CROSSCOMPILING)
    set(GS_PC_LIBS_PRIVATE "")
  else()
    set(GS_PC_LIBS_PRIVATE "-lm")
  endif()
  file(RELATIVE_PATH GS_PC_RELATIVE_PREFIX ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
  string(REGEX REPLACE "/$" "" GS_PC_RELATIVE_PREFIX "${GS_PC_RELATIVE_PREFIX}")
  configure_file(cmake/geoslew.pc.in ${CMAKE_CURRENT_BINARY_DIR}/geoslew.pc @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/geoslew.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()
