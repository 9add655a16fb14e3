# The Python package `fido`: the extension fido._fido (pybind11, over fido::fido and fido::sim)
# and the package's Python files and type stubs. Built into <build>/python/fido, where the tests
# import it (PYTHONPATH=<build>/python); `cmake --install <build> --component python` copies it
# into FIDO_PYTHON_INSTALL_DIR, the site-packages of the interpreter CMake found.
#
# The interpreter is the one in Python3_EXECUTABLE (FindPython3 takes the first python3 on PATH
# unless told): pass -DPython3_EXECUTABLE=/usr/bin/python3 for Debian's, or a venv's python.
# It needs NumPy (the module returns NumPy arrays) and, for the tests, pytest.
find_package(Python3 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

function(fido_python_require module package)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import ${module}"
                  RESULT_VARIABLE missing OUTPUT_QUIET ERROR_QUIET)
  if(missing)
    message(FATAL_ERROR "FIDO_BUILD_PYTHON: ${Python3_EXECUTABLE} cannot import ${module}. Install "
                        "${package} for that interpreter, or choose another with "
                        "-DPython3_EXECUTABLE=... (Debian's: /usr/bin/python3).")
  endif()
endfunction()
fido_python_require(numpy "python3-numpy (Debian) or numpy")
if(FIDO_BUILD_TESTS)
  fido_python_require(pytest "python3-pytest (Debian) or pytest")
endif()

# Empty means the site-packages of Python3_EXECUTABLE (a venv's python installs into the venv), asked
# again at every configure so that it follows a change of interpreter.
set(FIDO_PYTHON_INSTALL_DIR "" CACHE PATH
    "Where `cmake --install --component python` puts the fido package (empty: the interpreter's site-packages)")
if(FIDO_PYTHON_INSTALL_DIR)
  set(fido_python_install_dir ${FIDO_PYTHON_INSTALL_DIR})
else()
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                  OUTPUT_VARIABLE fido_python_install_dir OUTPUT_STRIP_TRAILING_WHITESPACE
                  COMMAND_ERROR_IS_FATAL ANY)
endif()
# For the tests (tests/python), which run under the same interpreter.
set(FIDO_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} PARENT_SCOPE)
message(STATUS "fido Python package: ${Python3_EXECUTABLE} (${Python3_VERSION}), installs into ${fido_python_install_dir}")

set(fido_python_dir ${PROJECT_BINARY_DIR}/python/fido)
# NO_EXTRAS: no link-time optimisation, which only slowed the link (the per-call cost is measured
# by bench/python/binding_overhead.py).
pybind11_add_module(fido_python MODULE NO_EXTRAS
  convert.cpp
  delayed_credit.cpp
  learner_interface.cpp
  learners.cpp
  module.cpp
  sim.cpp
)
set_target_properties(fido_python PROPERTIES OUTPUT_NAME _fido LIBRARY_OUTPUT_DIRECTORY ${fido_python_dir}
                      CXX_EXTENSIONS OFF)
target_compile_features(fido_python PRIVATE cxx_std_20)
target_include_directories(fido_python PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fido_python PRIVATE fido::fido fido::sim)
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  # Export only the module's init function, not the static fido libraries inside it.
  target_link_options(fido_python PRIVATE -Wl,--exclude-libs,ALL)
endif()
fido_set_warnings(fido_python)

set(fido_python_files __init__.py sim.py __init__.pyi sim.pyi py.typed)
foreach(file ${fido_python_files})
  configure_file(fido/${file} ${fido_python_dir}/${file} COPYONLY)
endforeach()

install(TARGETS fido_python LIBRARY DESTINATION ${fido_python_install_dir}/fido
        COMPONENT python EXCLUDE_FROM_ALL)
list(TRANSFORM fido_python_files PREPEND ${fido_python_dir}/)
install(FILES ${fido_python_files} DESTINATION ${fido_python_install_dir}/fido
        COMPONENT python EXCLUDE_FROM_ALL)
