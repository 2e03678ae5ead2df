# The `soro` Python package (docs/python.md): the extension module _soro (pybind11, Debian's
# pybind11-dev) and the package's Python files, assembled in build/python/soro so that
# PYTHONPATH=build/python python3 -c "import soro" works after the build; `cmake --install` puts the
# package into Debian's dist-packages.
#
# Debian's own Python (/usr/bin/python3, where python3-numpy lives) unless Python_EXECUTABLE is
# given: a python3 earlier on PATH (pyenv, a virtualenv) may lack numpy or another ABI.
# Not in the checking build: an AddressSanitizer module cannot be loaded into an uninstrumented
# interpreter.
if(SORO_SANITIZE)
  message(STATUS "soro: Python bindings not built with SORO_SANITIZE")
  return()
endif()
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 COMPONENTS Interpreter Development.Module Development.Embed)
find_package(pybind11 2.10 CONFIG)
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(WARNING "soro: Python bindings not built (python3-dev and pybind11-dev are needed; setup.sh installs them)")
  return()
endif()

set(SORO_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/soro)
pybind11_add_module(soro_python MODULE NO_EXTRAS module.cpp ControlLawBridge.cpp)
set_target_properties(soro_python PROPERTIES OUTPUT_NAME _soro LIBRARY_OUTPUT_DIRECTORY ${SORO_PYTHON_DIR})
target_link_libraries(soro_python PRIVATE soro)
target_compile_options(soro_python PRIVATE -Wall -Wextra)

# The interpreter embedded in `soro run` for PythonController (control/PythonController.h),
# loaded at run time from libsoro's directory; libsoro itself does not link Python.
set(soro_python_site_subdir python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages)
set(soro_python_site lib/${soro_python_site_subdir})
add_library(soro_python_embed SHARED embed.cpp)
target_link_libraries(soro_python_embed PRIVATE pybind11::embed ${CMAKE_DL_LIBS})
target_compile_definitions(soro_python_embed PRIVATE SORO_PYTHON_SITE_SUBDIR="${soro_python_site_subdir}")
set_target_properties(soro_python_embed PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
target_compile_options(soro_python_embed PRIVATE -Wall -Wextra)
add_dependencies(soro_python soro_python_embed)
install(TARGETS soro_python_embed LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# The package's Python files, copied next to the module whenever they change.
set(soro_python_files __init__.py env.py)
set(soro_python_copies)
foreach(file ${soro_python_files})
  add_custom_command(OUTPUT ${SORO_PYTHON_DIR}/${file}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/soro/${file} ${SORO_PYTHON_DIR}/${file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/soro/${file})
  list(APPEND soro_python_copies ${SORO_PYTHON_DIR}/${file})
endforeach()
add_custom_target(soro_python_files ALL DEPENDS ${soro_python_copies})
add_dependencies(soro_python soro_python_files)

# For tests/python: the interpreter the module was built for.
set_property(GLOBAL PROPERTY SORO_PYTHON_EXECUTABLE ${Python_EXECUTABLE})

# Installed where Debian's python3 looks in the install prefix: lib/python3.X/dist-packages (for
# /usr/local, /usr/local/lib/python3.11/dist-packages); the module finds libsoro in <prefix>/lib.
set_target_properties(soro_python PROPERTIES INSTALL_RPATH "$ORIGIN/../../..")
install(TARGETS soro_python LIBRARY DESTINATION ${soro_python_site}/soro)
foreach(file ${soro_python_files})
  install(FILES soro/${file} DESTINATION ${soro_python_site}/soro)
endforeach()
