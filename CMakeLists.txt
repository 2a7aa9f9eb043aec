cmake_minimum_required(VERSION 3.16)
project(geoslew VERSION 0.1.0 LANGUAGES C)

option(GS_REAL_DOUBLE "Build with double-precision gs_real_t (error studies)" OFF)
option(GS_BUILD_SHARED "Also build the shared library" ON)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

file(GLOB GS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/csrc/*.c)
set(GS_WARNINGS -Wall -Wextra -Wconversion -Wdouble-promotion -Wshadow -Wstrict-prototypes -Werror)

function(gs_configure target)
  target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_options(${target} PRIVATE ${GS_WARNINGS})
  if(GS_REAL_DOUBLE)
    target_compile_definitions(${target} PUBLIC GS_REAL_DOUBLE)
  endif()
endfunction()

add_library(geoslew_static STATIC ${GS_SOURCES})
set_target_properties(geoslew_static PROPERTIES OUTPUT_NAME geoslew)
gs_configure(geoslew_static)
if(NOT CMAKE_CROSSCOMPILING)
  target_link_libraries(geoslew_static PUBLIC m)
endif()

if(GS_BUILD_SHARED AND NOT CMAKE_CROSSCOMPILING)
  add_library(geoslew_shared SHARED ${GS_SOURCES})
  set_target_properties(geoslew_shared PROPERTIES OUTPUT_NAME geoslew POSITION_INDEPENDENT_CODE ON)
  gs_configure(geoslew_shared)
  target_link_libraries(geoslew_shared PUBLIC m)
endif()

if(NOT CMAKE_CROSSCOMPILING)
  add_executable(gs_example tools/example.c)
  target_link_libraries(gs_example PRIVATE geoslew_static)
  target_compile_options(gs_example PRIVATE ${GS_WARNINGS})
endif()

install(DIRECTORY include/geoslew DESTINATION include)
install(TARGETS geoslew_static ARCHIVE DESTINATION lib)
