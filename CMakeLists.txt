cmake_minimum_required(VERSION 3.25)
# The one version number: version.h (--version, the reports' tool_version), the CMake package's version file,
# the .deb. docs/stability.md says what a major, minor and patch change may break.
project(ffconform VERSION 0.2.0 LANGUAGES C CXX
  DESCRIPTION "Checks OpenGL fixed-function lighting and shading against Mesa, pixel by pixel")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(FFCONFORM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FFCONFORM_BUILD_TESTS "Build the Catch2 tests" ON)
option(FFCONFORM_BUILD_BENCH "Build the benchmarks in bench/ (never run by ctest)" ON)

# lld where the compiler can use it: it links the test programs about three times faster than ld.bfd (a test program
# with ASan: 0.64 s against 2.09 s), and CI links some 200 of them. FFCONFORM_USE_LLD=OFF keeps the system's default.
option(FFCONFORM_USE_LLD "Link with LLVM's lld where the compiler accepts -fuse-ld=lld" ON)
if(FFCONFORM_USE_LLD)
  include(CheckLinkerFlag)
  check_linker_flag(CXX -fuse-ld=lld FFCONFORM_LINKER_LLD)
  if(FFCONFORM_LINKER_LLD)
    add_link_options(-fuse-ld=lld)
  endif()
endif()

# No -ffast-math anywhere: the shim must reproduce Mesa's float operation order.
add_compile_options(-Wall -Wextra)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports std::string's operator+ inlined at -O2 as overlapping memcpy (GCC bug 105329).
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Wno-restrict>)
endif()
if(FFCONFORM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    # clang links its sanitizer runtime statically, into executables only; the shared libraries (the drop-in
    # libOSMesa.so.8, linked with --no-undefined, and the image codec module) need the shared runtime, and every
    # binary of the process must use the same one, so all link it (-shared-libasan), found through an rpath.
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libclang_rt.asan-${CMAKE_SYSTEM_PROCESSOR}.so
      OUTPUT_VARIABLE ffconform_asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(NOT IS_ABSOLUTE "${ffconform_asan_runtime}" OR NOT EXISTS "${ffconform_asan_runtime}")
      message(FATAL_ERROR "FFCONFORM_SANITIZE=ON with clang needs its shared ASan runtime, but "
        "`${CMAKE_CXX_COMPILER} -print-file-name=libclang_rt.asan-${CMAKE_SYSTEM_PROCESSOR}.so` gave "
        "\"${ffconform_asan_runtime}\"; install the compiler's runtime (Debian: libclang-rt-14-dev or clang-14)")
    endif()
    get_filename_component(ffconform_asan_runtime_dir "${ffconform_asan_runtime}" DIRECTORY)
    add_link_options(-shared-libasan "-Wl,-rpath,${ffconform_asan_runtime_dir}")
    # GCC's spellings the shim uses (gnu::always_inline on a lambda, GCC-only warning groups), which clang
    # ignores and says so. clang's -fsanitize=function (in "undefined"; GCC has no such check) flags every call
    # through a dlsym'ed pointer whose declared type names an opaque C handle as void* (OSMesaContext): the ABI
    # is the same, so it is left out.
    add_compile_options(-Wno-ignored-attributes -Wno-unknown-warning-option -fno-sanitize=function)
  endif()
endif()

# libFuzzer targets (tests/fuzz, docs/fuzzing.md): every library they link is built with coverage
# instrumentation and ASan+UBSan; only clang ships libFuzzer. The `fuzz` preset sets this up.
option(FFCONFORM_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only; the fuzz preset)" OFF)
if(FFCONFORM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT CMAKE_C_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FFCONFORM_FUZZ=ON needs clang, which ships libFuzzer, but the compilers are "
      "\"${CMAKE_C_COMPILER}\" (${CMAKE_C_COMPILER_ID}) and \"${CMAKE_CXX_COMPILER}\" (${CMAKE_CXX_COMPILER_ID}); "
      "configure with `cmake --preset fuzz` (clang-14, Debian package clang-14), or set CMAKE_C_COMPILER=clang and "
      "CMAKE_CXX_COMPILER=clang++ in a fresh build folder")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined
    # GCC's spellings the shim uses (gnu::always_inline on a lambda, GCC-only warning groups), which clang 14
    # ignores and says so: nothing to fix for a fuzzing build.
    -Wno-ignored-attributes -Wno-unknown-warning-option)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
# OpenImageIO through pkg-config: Debian bookworm's CMake config for it names /usr/include/opencv4,
# which libopenimageio-dev does not install, and Imath's Python targets, which it does not need.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
add_library(OpenImageIO::OpenImageIO ALIAS PkgConfig::OIIO)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(Threads REQUIRED)

# The install layout; the build tree mirrors it (ffconform in build/bin, the shim in build/lib/ffconform, the
# suites linked at build/share/ffconform/suites), so the binary finds its files relative to itself in both
# (core/include/ffconform/install_layout.h). Paths relative to the prefix, so an installed tree can be moved.
include(GNUInstallDirs)
set(FFCONFORM_INSTALL_PRIVATE_LIBDIR "${CMAKE_INSTALL_LIBDIR}/ffconform")
set(FFCONFORM_INSTALL_SUITESDIR "${CMAKE_INSTALL_DATADIR}/ffconform/suites")
set(FFCONFORM_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/ffconform")
foreach(dir IN ITEMS CMAKE_INSTALL_BINDIR CMAKE_INSTALL_LIBDIR CMAKE_INSTALL_DATADIR)
  if(IS_ABSOLUTE "${${dir}}")
    message(FATAL_ERROR "${dir}=\"${${dir}}\" is absolute; ffconform finds its files relative to its "
      "executable, so it must be relative to CMAKE_INSTALL_PREFIX (e.g. bin, lib, share)")
  endif()
endforeach()
file(RELATIVE_PATH FFCONFORM_BINDIR_TO_PREFIX "/prefix/${CMAKE_INSTALL_BINDIR}" "/prefix")
file(MAKE_DIRECTORY "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_DATADIR}/ffconform")
file(CREATE_LINK "${PROJECT_SOURCE_DIR}/scenes/suites" "${PROJECT_BINARY_DIR}/${FFCONFORM_INSTALL_SUITESDIR}" SYMBOLIC)
configure_file(cmake/version.h.in "${PROJECT_BINARY_DIR}/generated/ffconform/version.h" @ONLY)

include(cmake/FFConformSuite.cmake)

add_subdirectory(shim)
add_subdirectory(core)
add_subdirectory(scenes)
add_subdirectory(compare)
add_subdirectory(reference)
add_subdirectory(evaluate)
add_subdirectory(app)
add_subdirectory(glut)
add_subdirectory(examples)
add_subdirectory(capture)

if(FFCONFORM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
elseif(FFCONFORM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(FFCONFORM_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(cmake/install.cmake)
