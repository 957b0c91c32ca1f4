# python: the dronerl Python module (pybind11): Gymnasium-style envs, a batched VectorEnv, the
# greedy policy of a checkpoint, the learner's status. Built into build/python/dronerl/, so
# `PYTHONPATH=build/python python3 -c 'import dronerl'` works after the normal build.
# May depend on: everything but tools/ (it uses up to app); pybind11, numpy (at run time).
# Debian's numpy and pybind11 belong to /usr/bin/python3, so the module is built for it.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)

set(DRONERL_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "where the Python package lands")
set(DRONERL_PYTHON ${Python_EXECUTABLE} CACHE INTERNAL "the Python the module is built for")
file(GLOB py_core_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER py_core_srcs EXCLUDE REGEX "module\\.cc$")
# The C++ side (no Python in it), also linked by tests; module.cc only binds it.
add_library(dronerl_python_core STATIC ${py_core_srcs})
target_link_libraries(dronerl_python_core PUBLIC dronerl_app)
target_include_directories(dronerl_python_core PUBLIC ${PROJECT_SOURCE_DIR})

pybind11_add_module(dronerl_python MODULE NO_EXTRAS module.cc)
target_link_libraries(dronerl_python PRIVATE dronerl_python_core)
target_compile_definitions(dronerl_python PRIVATE DRONERL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(dronerl_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${DRONERL_PYTHON_DIR}/dronerl)

# The package's pure-Python files, copied beside the extension (re-copied when they change).
file(GLOB py_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dronerl/*.py)
foreach(f ${py_files})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${DRONERL_PYTHON_DIR}/dronerl/${name} COPYONLY)
endforeach()
