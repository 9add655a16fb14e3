# Tests of the public learner API (include/fido/*.h), as a robot program uses it.
fido_test(control_system_test control_system_test.cpp)
fido_test(discrete_q_learner_test discrete_q_learner_test.cpp)
fido_test(learner_contract_test learner_contract_test.cpp)
fido_test(persistence_test persistence_test.cpp)
fido_test(kernel_q_learner_test kernel_q_learner_test.cpp)
fido_test(memory_bound_test memory_bound_test.cpp)
# It counts the heap by interposing malloc, which a static (cross) or sanitized build cannot do.
if(CMAKE_CROSSCOMPILING OR FIDO_SANITIZE)
  target_compile_definitions(memory_bound_test PRIVATE FIDO_TEST_NO_MALLOC_HOOK)
endif()
