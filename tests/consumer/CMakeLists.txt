# An outside project that uses an installed geoslew (tests/test_cmake_package.py).
cmake_minimum_required(VERSION 3.16)
project(geoslew_consumer LANGUAGES C)
find_package(geoslew 0.1 REQUIRED)
add_executable(consumer main.c)
target_link_libraries(consumer PRIVATE geoslew::geoslew)
target_compile_options(consumer PRIVATE -Wall -Wextra -Wconversion -Werror)
if(CMAKE_CROSSCOMPILING)
  # bare metal: newlib's crt0 and system-call stubs; the test runs main() under emulation
  target_link_options(consumer PRIVATE --specs=nosys.specs)
  target_compile_definitions(consumer PRIVATE GS_CONSUMER_BARE_METAL)
endif()
file(WRITE ${CMAKE_BINARY_DIR}/geoslew_found.txt
     "version=${geoslew_VERSION} real_double=${geoslew_REAL_DOUBLE} fixed_kernels=${geoslew_FIXED_KERNELS}\n")
