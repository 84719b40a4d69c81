cmake_minimum_required(VERSION 3.20)
project(slsdem VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(SLSDEM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SLSDEM_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(SLSDEM_BUILD_TESTS "Build the tests" ON)
option(SLSDEM_BUILD_BENCH "Build the benchmarks" ON)

add_compile_options(-Wall -Wextra)
# Nothing reads errno after a math call; without this, sqrt in a loop keeps a
# scalar error path and the contact loops do not vectorise.
add_compile_options(-fno-math-errno)
add_compile_definitions(_POSIX_C_SOURCE=200809L _XOPEN_SOURCE=700)
if(SLSDEM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
set(SLSDEM_MODULE_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/slsdem/modules")
# Modules of the build tree go here, so tests and the CLI find them without installing.
set(SLSDEM_BUILD_MODULE_DIR "${CMAKE_BINARY_DIR}/modules")

find_package(PkgConfig REQUIRED)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
pkg_check_modules(GLIB REQUIRED IMPORTED_TARGET glib-2.0)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(OpenMP COMPONENTS C)

add_subdirectory(sdk)
add_subdirectory(core)

# Every module folder modules/<family>/<variant>/ has its own short CMakeLists.txt.
file(GLOB SLSDEM_MODULE_DIRS LIST_DIRECTORIES true ${CMAKE_SOURCE_DIR}/modules/*/*)
foreach(dir ${SLSDEM_MODULE_DIRS})
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

if(SLSDEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SLSDEM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
