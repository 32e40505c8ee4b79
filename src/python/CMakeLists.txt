# The Python module `adam` (docs/python.md): the package adam/ (its __init__.py) and the
# extension adam/_adam, both put in BUILD/python so that PYTHONPATH=build/python imports it.
pybind11_add_module(adam_python MODULE module.cpp options.cpp simulate.cpp problem.cpp env.cpp search.cpp)
set_target_properties(adam_python PROPERTIES OUTPUT_NAME _adam
                                             LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/adam)
target_link_libraries(adam_python PRIVATE adam_reports adam_viewer adam_optim adam_sim adam_geometry adam_core)
target_include_directories(adam_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The package's Python files, copied at build time (a change to them is picked up by the next build).
set(ADAM_PYTHON_FILES __init__.py env.py)
foreach(f ${ADAM_PYTHON_FILES})
  add_custom_command(TARGET adam_python POST_BUILD
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/adam/${f}
                             ${PROJECT_BINARY_DIR}/python/adam/${f})
endforeach()
