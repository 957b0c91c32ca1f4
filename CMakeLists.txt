# dronerl: a distributed A2C system for training and comparing drone navigation agents.
# Each folder is one library target; programs land in build/bin/.
cmake_minimum_required(VERSION 3.25)
project(dronerl VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O3 -g -DNDEBUG")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# std::sqrt and friends need not set errno (nothing reads it), which lets loops over them
# vectorise (the optimizer step is one).
add_compile_options(-fno-math-errno)
# The libraries also go into the Python module (a shared object), so everything is position
# independent; -fno-semantic-interposition keeps calls inside a library direct and inlinable.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fno-semantic-interposition)
# -DDRONERL_MARCH=native lets Eigen use the machine's AVX2/AVX-512 (the A2C update ~2.5x faster
# than the SSE2 baseline); deploy/build.sh builds native, the container image x86-64-v3.
# Results stay bit-identical between serial and distributed training either way: inference is
# row-exact on every CPU (common/nn/affine_rows.h) and the learner sees one batch layout.
set(DRONERL_MARCH "" CACHE STRING "-march= target: empty (portable), native, x86-64-v3, ...")
if(DRONERL_MARCH)
  add_compile_options(-march=${DRONERL_MARCH})
  # GCC 12 warns inside Eigen's AVX-512 intrinsics (a false positive of its own headers).
  add_compile_options(-Wno-maybe-uninitialized)
endif()

# The build line: the commit (`git describe --always --dirty` when CMake configures; CMake
# re-runs after each commit or checkout, since it depends on the git directory's HEAD log) and
# the flags of this build tree. `dronerl --version` prints it; config.yaml, checkpoints, status
# and every bench JSON record it (common/base/build_info.h). Without git (the image's build
# context has no .git) the commit reads "unknown".
set(DRONERL_COMMIT unknown)
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} RESULT_VARIABLE git_rc
                  OUTPUT_VARIABLE git_describe OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --absolute-git-dir
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE git_dir
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(git_rc EQUAL 0 AND git_describe)
    set(DRONERL_COMMIT ${git_describe})
  endif()
  if(git_dir AND EXISTS ${git_dir}/logs/HEAD)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${git_dir}/logs/HEAD)
  endif()
endif()
if(DRONERL_MARCH)
  set(build_march "-march=${DRONERL_MARCH}")
else()
  set(build_march "portable")
endif()
set(DRONERL_BUILD_LINE "dronerl ${PROJECT_VERSION} commit ${DRONERL_COMMIT}, ${CMAKE_BUILD_TYPE}, ${build_march}, ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")

# Every dependency is a Debian 12 package (deploy/install-deps.sh installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Bullet REQUIRED)
find_package(Protobuf REQUIRED)
find_package(cppzmq REQUIRED)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json REQUIRED)

# Bullet's CMake config gives bare names and relative include dirs.
add_library(dronerl_bullet INTERFACE)
target_include_directories(dronerl_bullet SYSTEM INTERFACE ${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR})
target_link_libraries(dronerl_bullet INTERFACE BulletDynamics BulletCollision LinearMath)

# A folder's library: every .cc of the folder except a program's main (*_main.cc), linked
# against `deps`; includes are rooted at the project ("common/sim/world.h"). A folder with no
# sources is an interface library of the same name. The dependency rule between the folders is
# written in deploy/check-layout.sh, which checks every #include and every link line against it.
function(dronerl_folder_library name)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
  list(FILTER srcs EXCLUDE REGEX "_main\\.cc$")
  if(srcs)
    add_library(${name} STATIC ${srcs})
    target_link_libraries(${name} PUBLIC ${ARGN})
    target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  else()
    add_library(${name} INTERFACE)
    target_link_libraries(${name} INTERFACE ${ARGN})
    target_include_directories(${name} INTERFACE ${PROJECT_SOURCE_DIR})
  endif()
endfunction()

enable_testing()
add_subdirectory(proto)
add_subdirectory(common)
add_subdirectory(learner)
add_subdirectory(worker)
add_subdirectory(relay)
add_subdirectory(bench)
add_subdirectory(tools)
# The Python module (pybind11); the container image builds only the programs, without it.
option(DRONERL_PYTHON "build the dronerl Python module (python/)" ON)
if(DRONERL_PYTHON)
  add_subdirectory(python)
endif()
add_subdirectory(tests)
