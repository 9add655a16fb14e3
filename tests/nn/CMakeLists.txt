fido_test(network_test network_test.cpp)
fido_test(trainer_test trainer_test.cpp)
fido_test(parameters_test parameters_test.cpp)
