fido_test(wire_fitting_test wire_fitting_test.cpp)
fido_test(replay_memory_test replay_memory_test.cpp)
fido_test(learning_test learning_test.cpp LABELS learning)
# The kernel learner's parts (src/rl/kernel).
fido_test(kernel_incremental_cholesky_test kernel/incremental_cholesky_test.cpp)
fido_test(kernel_model_test kernel/kernel_model_test.cpp)
fido_test(delayed_credit_test delayed_credit_test.cpp)
fido_test(live_explorer_test live_explorer_test.cpp)
