fido_test(wire_fitting_test wire_fitting_test.cpp)
fido_test(replay_memory_test replay_memory_test.cpp)
fido_test(learning_test learning_test.cpp LABELS learning)
