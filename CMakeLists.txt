cmake_minimum_required(VERSION 3.25)
project(warpreel VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(WARPREEL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WARPREEL_FUZZ "Build the libFuzzer targets (clang only)" OFF)

find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(FONTCONFIG REQUIRED IMPORTED_TARGET fontconfig)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET
  libavcodec libavformat libavutil libswscale)
# libavfilter's headers only: the module loads the library when it writes a GIF (gif_encoder.cpp)
pkg_check_modules(LIBAVFILTER REQUIRED libavfilter)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)
find_package(glm REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Boost REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Catch2 REQUIRED)

add_compile_options(-Wall -Wextra)
if(WARPREEL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# The scenes of animations/ are compiled in, so built-in scenes work from any folder.
file(GLOB WARPREEL_SCENES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/animations/*.toml)
set(WARPREEL_BUILTIN_CPP ${CMAKE_BINARY_DIR}/generated/builtin_scenes.cpp)
add_custom_command(
  OUTPUT ${WARPREEL_BUILTIN_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${WARPREEL_BUILTIN_CPP} -DSCENES="${WARPREEL_SCENES}"
          -P ${CMAKE_SOURCE_DIR}/src/scene/embed_scenes.cmake
  DEPENDS ${WARPREEL_SCENES} ${CMAKE_SOURCE_DIR}/src/scene/embed_scenes.cmake
  COMMENT "Embedding the scenes of animations/")

# The encoder module: all that needs libav, loaded by warpreel the first time it writes or reads
# a video (see src/encode/module.h), so the commands that draw stills start without libav's
# 130 libraries. Hidden visibility keeps its definitions apart from warpreel's loader, which
# defines the same API names and calls through the module's table.
file(GLOB WARPREEL_ENCODE_SOURCES CONFIGURE_DEPENDS src/encode/*.cpp)
list(FILTER WARPREEL_ENCODE_SOURCES EXCLUDE REGEX ".*/loader\\.cpp$")
add_library(warpreel_encode SHARED ${WARPREEL_ENCODE_SOURCES})
set_target_properties(warpreel_encode PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(warpreel_encode PRIVATE src)
target_include_directories(warpreel_encode PRIVATE ${LIBAVFILTER_INCLUDE_DIRS})
target_link_libraries(warpreel_encode PRIVATE PkgConfig::LIBAV fmt::fmt Threads::Threads ${CMAKE_DL_LIBS})
if(NOT WARPREEL_SANITIZE)
  target_link_options(warpreel_encode PRIVATE -Wl,--no-undefined)
endif()

file(GLOB_RECURSE WARPREEL_ENGINE_SOURCES CONFIGURE_DEPENDS
  src/math/*.cpp src/tex/*.cpp src/warps/*.cpp src/formula/*.cpp src/stats/*.cpp src/scene/*.cpp src/anim/*.cpp
  src/render/*.cpp)
add_library(warpreel_engine STATIC ${WARPREEL_ENGINE_SOURCES} ${WARPREEL_BUILTIN_CPP}
  src/encode/loader.cpp src/encode/names.cpp)
# The line rasterizer's per-pixel loop takes square roots of sums of squares, never negative: without
# errno to set, it compiles to vector code; without fused multiply-adds its AVX-512 row gives the
# portable row's bytes
set_source_files_properties(src/render/line_raster.cpp
  PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-ffp-contract=off")
# The same for the dot sprites' AVX-512 columns: the portable loop's doubles, with no fused
# multiply-adds
set_source_files_properties(src/render/dot_sprites.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
# The same for the colours by density: the vector path computes the scalar path's doubles
set_source_files_properties(src/render/colormap.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
target_include_directories(warpreel_engine PUBLIC src)
target_link_libraries(warpreel_engine
  PUBLIC glm::glm fmt::fmt tomlplusplus::tomlplusplus Boost::headers Threads::Threads ${CMAKE_DL_LIBS}
  PRIVATE PkgConfig::MUPARSER PkgConfig::CAIRO PkgConfig::FONTCONFIG ZLIB::ZLIB)
# glibc's vector maths (libmvec) for the colours by density (src/render/colormap.cpp)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_link_libraries(warpreel_engine PRIVATE mvec)
endif()
add_dependencies(warpreel_engine warpreel_encode)

# `warpreel serve`'s server and `warpreel bench`'s measurements, each a library of its own that
# the command-line front (src/app) calls. The page of `warpreel serve` is compiled in, so it is
# served from any folder.
file(GLOB WARPREEL_SERVE_SOURCES CONFIGURE_DEPENDS src/serve/*.cpp)
file(GLOB WARPREEL_SERVE_ASSETS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/assets/serve/*)
set(WARPREEL_ASSETS_CPP ${CMAKE_BINARY_DIR}/generated/serve_assets.cpp)
add_custom_command(
  OUTPUT ${WARPREEL_ASSETS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${WARPREEL_ASSETS_CPP} -DASSETS="${WARPREEL_SERVE_ASSETS}"
          -P ${CMAKE_SOURCE_DIR}/src/serve/embed_assets.cmake
  DEPENDS ${WARPREEL_SERVE_ASSETS} ${CMAKE_SOURCE_DIR}/src/serve/embed_assets.cmake
  COMMENT "Embedding the page of warpreel serve")
add_library(warpreel_serve STATIC ${WARPREEL_SERVE_SOURCES} ${WARPREEL_ASSETS_CPP})
target_link_libraries(warpreel_serve PUBLIC warpreel_engine PkgConfig::HTTPLIB)

file(GLOB WARPREEL_BENCH_SOURCES CONFIGURE_DEPENDS src/bench/*.cpp)
add_library(warpreel_bench STATIC ${WARPREEL_BENCH_SOURCES})
target_link_libraries(warpreel_bench PUBLIC warpreel_engine)

file(GLOB WARPREEL_APP_SOURCES CONFIGURE_DEPENDS src/app/*.cpp)
list(FILTER WARPREEL_APP_SOURCES EXCLUDE REGEX ".*/main\\.cpp$")
add_library(warpreel_app STATIC ${WARPREEL_APP_SOURCES})
target_link_libraries(warpreel_app PUBLIC warpreel_serve warpreel_bench warpreel_engine CLI11::CLI11)
add_executable(warpreel src/app/main.cpp)
target_link_libraries(warpreel PRIVATE warpreel_app)
if(WARPREEL_SANITIZE)
  target_sources(warpreel PRIVATE src/sanitize_defaults.cpp)
endif()

enable_testing()
include(CTest)
include(Catch)
file(GLOB WARPREEL_TEST_SOURCES CONFIGURE_DEPENDS tests/test_*.cpp)
# test_yuv checks the module's colour conversion against swscale directly
add_executable(warpreel_tests tests/main.cpp ${WARPREEL_TEST_SOURCES} src/encode/yuv.cpp)
if(WARPREEL_SANITIZE)
  target_sources(warpreel_tests PRIVATE src/sanitize_defaults.cpp)
endif()
target_link_libraries(warpreel_tests PRIVATE warpreel_app Catch2::Catch2
  PkgConfig::LIBAV PkgConfig::CAIRO)
target_compile_definitions(warpreel_tests PRIVATE
  WARPREEL_BINARY="$<TARGET_FILE:warpreel>"
  WARPREEL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(warpreel_tests warpreel)
catch_discover_tests(warpreel_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR} PROPERTIES TIMEOUT 240)

# A folder includes only from itself and the folders below it (docs/architecture.md)
add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR}/src
         -P ${CMAKE_SOURCE_DIR}/tests/layering.cmake)

# `warpreel serve` driven in headless Chromium; exit 77 (skipped) without chromium or playwright-core
find_program(WARPREEL_NODE node)
if(WARPREEL_NODE)
  add_test(NAME serve_browser
    COMMAND ${WARPREEL_NODE} ${CMAKE_SOURCE_DIR}/tests/browser/serve.spec.mjs $<TARGET_FILE:warpreel>
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
else()
  add_test(NAME serve_browser COMMAND sh -c "echo 'skipped: node is not installed'; exit 77")
endif()
set_tests_properties(serve_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180)

if(WARPREEL_FUZZ)
  # libFuzzer targets for the scene loader and the --set parser. They are built from the sources
  # a scene needs (no libav, no Cairo) with toml++ compiled in rather than linked, so that its
  # parser is instrumented too; ASan and UBSan turn a bad read or an overflow into a crash.
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "WARPREEL_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  file(GLOB WARPREEL_FUZZ_CORE_SOURCES CONFIGURE_DEPENDS
    src/math/*.cpp src/warps/*.cpp src/formula/*.cpp src/scene/*.cpp src/anim/*.cpp src/stats/*.cpp)
  set(WARPREEL_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_library(warpreel_fuzz_core STATIC ${WARPREEL_FUZZ_CORE_SOURCES} ${WARPREEL_BUILTIN_CPP})
  target_include_directories(warpreel_fuzz_core PUBLIC src)
  target_compile_definitions(warpreel_fuzz_core PUBLIC TOML_HEADER_ONLY=1)
  target_compile_options(warpreel_fuzz_core PUBLIC ${WARPREEL_FUZZ_FLAGS} -fsanitize=fuzzer-no-link)
  target_link_libraries(warpreel_fuzz_core PUBLIC glm::glm fmt::fmt Boost::headers Threads::Threads
    PkgConfig::MUPARSER)
  foreach(fuzz_target fuzz_scene fuzz_set)
    add_executable(${fuzz_target} tests/fuzz/${fuzz_target}.cpp)
    target_include_directories(${fuzz_target} PRIVATE tests)
    target_link_libraries(${fuzz_target} PRIVATE warpreel_fuzz_core)
    target_link_options(${fuzz_target} PRIVATE ${WARPREEL_FUZZ_FLAGS} -fsanitize=fuzzer)
  endforeach()
endif()
