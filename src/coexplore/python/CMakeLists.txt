# The `coexplore` Python module (pybind11): a thin client of the engine, the
# objectives and the simulator. Built when COEXPLORE_PYTHON is on (the default
# when pybind11 and Python's development files are found).
pybind11_add_module(coexplore_python NO_EXTRAS module.cc convert.cc config.cc map.cc engine.cc objective.cc sim.cc)
set_target_properties(coexplore_python PROPERTIES OUTPUT_NAME coexplore)
target_compile_options(coexplore_python PRIVATE -Wall -Wextra)
target_compile_definitions(coexplore_python PRIVATE COEXPLORE_VERSION="${PROJECT_VERSION}")
target_link_libraries(coexplore_python PRIVATE coexplore_experiments coexplore_sim coexplore_engine)
# The stub beside the module, so the build tree is importable and type-checkable as installed.
add_custom_command(TARGET coexplore_python POST_BUILD
                   COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/coexplore.pyi
                           $<TARGET_FILE_DIR:coexplore_python>/coexplore.pyi)
install(TARGETS coexplore_python LIBRARY DESTINATION ${COEXPLORE_PYTHON_INSTALL_DIR})
install(FILES coexplore.pyi DESTINATION ${COEXPLORE_PYTHON_INSTALL_DIR})

if(COEXPLORE_BUILD_TESTS)
  # pytest with Debian's interpreter, the module from this build tree and the
  # `coexplore` command next to it (the tests compare against its outputs).
  add_test(NAME python_bindings
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test
                   ${PROJECT_SOURCE_DIR}/examples/python)
  set_tests_properties(python_bindings PROPERTIES LABELS python TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:coexplore_python>;COEXPLORE_CLI=$<TARGET_FILE:coexplore_cli>;COEXPLORE_SOURCE_DIR=${PROJECT_SOURCE_DIR};COEXPLORE_BUILD_DIR=${PROJECT_BINARY_DIR};COEXPLORE_PYTHON_INSTALL_DIR=${COEXPLORE_PYTHON_INSTALL_DIR}")
endif()
