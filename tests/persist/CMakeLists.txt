fido_test(model_format_test model_format_test.cpp)
fido_test(byte_io_test byte_io_test.cpp)
