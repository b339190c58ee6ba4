# Panda's generated controller in a CMake project (docs/c.md, "CMake"): the crate is generated
# with the tvsmc CLI and built with cargo at build time, and its static library is an imported
# target the programs link. The same programs as the Makefile's `panda` and `panda_cpp`; `ctest`
# runs them (exit 0 when they agree with the ticks `tvsmc serve` recorded).
#
#   cmake -S examples/c -B build/c -DTVSMC=target/release/tvsmc
#   cmake --build build/c && ctest --test-dir build/c
#
# Options: TVSMC (the CLI), TVSMC_CONFIG (the robot config), TVSMC_CRATE_DIR (where the crate
# is generated; an existing crate there is regenerated only when the config is newer), CARGO.
cmake_minimum_required(VERSION 3.16)
project(tvsmc_panda_example LANGUAGES C CXX)

set(ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../..")
set(TVSMC "${ROOT}/target/release/tvsmc" CACHE FILEPATH "the tvsmc CLI")
set(TVSMC_CONFIG "${ROOT}/configs/panda-joint-sine.toml" CACHE FILEPATH "the robot config")
set(TVSMC_CRATE_DIR "${CMAKE_BINARY_DIR}/panda-controller" CACHE PATH "the generated crate")
set(CARGO "cargo" CACHE STRING "cargo")
set(CARGO_FLAGS "" CACHE STRING "extra flags of cargo build")

# 1. The crate: `tvsmc generate` (it replaces a crate it wrote earlier, atomically).
set(CRATE_STAMP "${TVSMC_CRATE_DIR}/Cargo.toml")
add_custom_command(
  OUTPUT "${CRATE_STAMP}"
  COMMAND "${TVSMC}" generate --config "${TVSMC_CONFIG}" --out "${TVSMC_CRATE_DIR}"
  DEPENDS "${TVSMC_CONFIG}"
  COMMENT "tvsmc generate: Panda's controller crate"
  VERBATIM)

# 2. Its static library: cargo decides whether it is up to date, so the step always runs.
set(LIB "${TVSMC_CRATE_DIR}/target/release/libtvsmc_panda_controller.a")
separate_arguments(CARGO_FLAGS_LIST UNIX_COMMAND "${CARGO_FLAGS}")
add_custom_target(panda_controller_crate
  COMMAND "${CARGO}" build --release ${CARGO_FLAGS_LIST}
  WORKING_DIRECTORY "${TVSMC_CRATE_DIR}"
  DEPENDS "${CRATE_STAMP}"
  BYPRODUCTS "${LIB}"
  COMMENT "cargo build --release: libtvsmc_panda_controller.a"
  VERBATIM)

# 3. The library as an imported target; the header (include/) and the recorded ticks
# (tests/c/ticks.h) are the crate's. A static Rust library needs the platform's libm, threads
# and dl (std's dependencies).
add_library(tvsmc_panda STATIC IMPORTED GLOBAL)
set_target_properties(tvsmc_panda PROPERTIES IMPORTED_LOCATION "${LIB}")
add_dependencies(tvsmc_panda panda_controller_crate)
find_package(Threads REQUIRED)
set(HOST_LIBS m Threads::Threads ${CMAKE_DL_LIBS})

foreach(prog panda panda_cpp)
  if(prog STREQUAL "panda")
    add_executable(${prog} panda.c)
    set_target_properties(${prog} PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
  else()
    add_executable(${prog} panda.cpp)
    set_target_properties(${prog} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
  endif()
  # Not on the imported target: its directories exist only once the crate is generated.
  target_include_directories(${prog} PRIVATE "${TVSMC_CRATE_DIR}/include" "${TVSMC_CRATE_DIR}/tests/c")
  target_compile_options(${prog} PRIVATE -Wall -Wextra -Werror -pedantic)
  target_link_libraries(${prog} PRIVATE tvsmc_panda ${HOST_LIBS})
endforeach()

enable_testing()
add_test(NAME panda COMMAND panda)
add_test(NAME panda_cpp COMMAND panda_cpp)
