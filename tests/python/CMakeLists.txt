# The Python module's tests (pytest, Debian's python3-pytest), one ctest per file, run against
# build/python with the programs they start from build/bin.
file(GLOB py_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
set(py_env PYTHONPATH=${DRONERL_PYTHON_DIR} DRONERL_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    DRONERL_BIN_DIR=${CMAKE_RUNTIME_OUTPUT_DIRECTORY} PYTHONDONTWRITEBYTECODE=1)
foreach(t ${py_tests})
  get_filename_component(name ${t} NAME_WE)
  add_test(NAME Python.${name}
           COMMAND ${DRONERL_PYTHON} -m pytest -q -p no:cacheprovider ${t}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(Python.${name} PROPERTIES ENVIRONMENT "${py_env}" TIMEOUT 300)
endforeach()
# docs/python.md's PyTorch example with a tiny budget; skipped (77) where python3-torch is absent.
add_test(NAME Python.train_torch_example
         COMMAND ${DRONERL_PYTHON} ${PROJECT_SOURCE_DIR}/python/examples/train_torch.py
                 --steps 6000 --envs 8 --config ${PROJECT_SOURCE_DIR}/configs/smoke.yaml --check)
set_tests_properties(Python.train_torch_example PROPERTIES ENVIRONMENT "${py_env}" TIMEOUT 300
                     SKIP_RETURN_CODE 77)
