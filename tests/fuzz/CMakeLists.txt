# libFuzzer targets of every decoder, built by deploy/fuzz.sh into build-fuzz/ with Debian's
# clang (-fsanitize=fuzzer,address,undefined). A project of its own, apart from the main build:
# it compiles only the sources the decoders need (no Bullet, no Eigen, no networks), so the
# short CI run costs little. Each target is one <name>_fuzz.cc; seeds in corpus/<name>/.
cmake_minimum_required(VERSION 3.25)
project(dronerl_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
get_filename_component(root ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

find_package(Protobuf REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZMQ REQUIRED IMPORTED_TARGET libzmq)

set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined
               -fno-omit-frame-pointer)
add_compile_options(-O1 -g ${sanitizers} -fsanitize=fuzzer-no-link)
add_link_options(${sanitizers})

# The schemas, generated here (protobuf_generate misplaces sources outside this folder).
set(generated)
foreach(schema wire policy checkpoint)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${schema}.pb)
  add_custom_command(OUTPUT ${out}.cc ${out}.h
    COMMAND protobuf::protoc --cpp_out=${CMAKE_CURRENT_BINARY_DIR} -I ${root}/proto
            ${root}/proto/${schema}.proto
    DEPENDS ${root}/proto/${schema}.proto)
  list(APPEND generated ${out}.cc)
endforeach()
add_library(fuzz_proto STATIC ${generated})
target_include_directories(fuzz_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR} ${root})
target_link_libraries(fuzz_proto PUBLIC protobuf::libprotobuf)

# The decoders, each from its own library's sources.
add_library(fuzz_decoders STATIC
  ${root}/common/base/status.cc
  ${root}/common/wire/wire.cc ${root}/common/wire/wire_bounds.cc
  ${root}/common/wire/eval_wire.cc
  ${root}/common/net/curve_keys.cc
  ${root}/common/rl/checkpoint.cc
  ${root}/common/config/options_yaml.cc ${root}/common/app/config.cc
  ${root}/common/sim/env_options.cc
  ${root}/common/plan/movingai.cc ${root}/common/plan/occupancy_grid.cc
  ${root}/common/plan/grid_planner.cc)
target_link_libraries(fuzz_decoders PUBLIC fuzz_proto yaml-cpp PkgConfig::ZMQ spdlog::spdlog)

file(GLOB targets CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cc)
foreach(source ${targets})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE fuzz_decoders)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
