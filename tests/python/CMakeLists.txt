# The Python package's tests: pytest (Debian's python3-pytest), run by the interpreter the package
# was built for (FIDO_PYTHON_EXECUTABLE, from src/python), against the package in the build tree.
# Label `python`; the flash learning test also has `learning`, like the C++ learning tests.

# The C++ side of the model interchange test.
add_executable(fido_python_model_tool model_tool.cpp)
target_link_libraries(fido_python_model_tool PRIVATE fido::fido)
fido_set_warnings(fido_python_model_tool)

set(fido_pytest_env
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
    "PYTHONDONTWRITEBYTECODE=1"
    "FIDO_MODEL_TOOL=$<TARGET_FILE:fido_python_model_tool>"
    "FIDO_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

# fido_pytest(NAME FILE [LABELS label...]): one pytest file as one CTest test.
function(fido_pytest name file)
  cmake_parse_arguments(ARG "" "" "LABELS" ${ARGN})
  add_test(NAME ${name}
           COMMAND ${FIDO_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/${file})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${fido_pytest_env}"
                       LABELS "python;${ARG_LABELS}")
endfunction()

fido_pytest(python_learners test_learners.py)
fido_pytest(python_bad_input test_bad_input.py)
fido_pytest(python_persistence test_persistence.py)
fido_pytest(python_interchange test_interchange.py)
fido_pytest(python_threads test_threads.py)
fido_pytest(python_sim test_sim.py)
fido_pytest(python_stubs test_stubs.py)
fido_pytest(python_examples test_examples.py)
fido_pytest(python_learning test_learning.py LABELS learning)

# The binding-overhead benchmark (bench/python) runs, a few calls only; its timings are not checked.
add_test(NAME python_bench_smoke
         COMMAND ${FIDO_PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/python/binding_overhead.py --quick)
set_tests_properties(python_bench_smoke PROPERTIES ENVIRONMENT "${fido_pytest_env}" LABELS python)
add_test(NAME python_bench_smoke_kernel
         COMMAND ${FIDO_PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/python/binding_overhead.py --quick
                 --learner kernel)
set_tests_properties(python_bench_smoke_kernel PROPERTIES ENVIRONMENT "${fido_pytest_env}"
                     LABELS python)
fido_pytest(python_delayed_credit test_delayed_credit.py)
