# Install test: cmake --install into a temporary prefix, then find_package(fido CONFIG) from a
# separate consumer project. It builds the library from scratch, so it is slow; run it alone with
#   ctest -L install
add_test(NAME install_find_package
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_install_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(install_find_package PROPERTIES LABELS "install" TIMEOUT 600)
