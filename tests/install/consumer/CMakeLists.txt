# A stand-alone project that uses an installed Fido exactly as a user's robot program would:
# find_package(fido CONFIG) and link fido::fido, nothing from Fido's source tree.
cmake_minimum_required(VERSION 3.21)
project(fido_install_consumer LANGUAGES CXX)

find_package(fido 0.1 CONFIG REQUIRED)

add_executable(fido_consumer main.cpp)
target_link_libraries(fido_consumer PRIVATE fido::fido)
