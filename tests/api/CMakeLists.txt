# Tests of the public learner API (include/fido/*.h), as a robot program uses it.
fido_test(control_system_test control_system_test.cpp)
fido_test(discrete_q_learner_test discrete_q_learner_test.cpp)
fido_test(persistence_test persistence_test.cpp)
