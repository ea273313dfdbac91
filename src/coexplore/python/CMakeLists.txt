# The `coexplore` Python module (pybind11): a thin client of the engine, the
# objectives and the simulator. Built unless COEXPLORE_PYTHON is OFF (AUTO, the
# default: when pybind11 and Python's development files are found).
pybind11_add_module(coexplore_python NO_EXTRAS module.cc convert.cc config.cc map.cc engine.cc objective.cc sim.cc)
set_target_properties(coexplore_python PROPERTIES OUTPUT_NAME coexplore)
target_compile_options(coexplore_python PRIVATE -Wall -Wextra)
target_compile_definitions(coexplore_python PRIVATE COEXPLORE_VERSION="${PROJECT_VERSION}")
target_link_libraries(coexplore_python PRIVATE coexplore_experiments coexplore_sim coexplore_engine)
# The stub as a PEP 561 stub-only package beside the module,
# coexplore-stubs/__init__.pyi: type checkers (mypy, pyright) take a stub of
# an installed module from such a package, never from a lone coexplore.pyi
# beside it, and the import system does not see it. The build tree has the
# layout of the install tree, so both import and type-check alike.
add_custom_command(TARGET coexplore_python POST_BUILD
                   COMMAND ${CMAKE_COMMAND} -E make_directory $<TARGET_FILE_DIR:coexplore_python>/coexplore-stubs
                   COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/coexplore.pyi
                           $<TARGET_FILE_DIR:coexplore_python>/coexplore-stubs/__init__.pyi)
install(TARGETS coexplore_python LIBRARY DESTINATION ${COEXPLORE_PYTHON_INSTALL_DIR})
install(FILES coexplore.pyi DESTINATION ${COEXPLORE_PYTHON_INSTALL_DIR}/coexplore-stubs RENAME __init__.pyi)

if(COEXPLORE_BUILD_TESTS)
  # pytest with Debian's interpreter, one ctest test per file: the module from
  # this build tree, the `coexplore` command beside it (several tests compare
  # with its outputs), no bytecode or cache written into the source tree.
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/test_*.py)
  foreach(file ${python_tests})
    get_filename_component(name ${file} NAME_WE)
    string(REGEX REPLACE "^test_" "python_module_" name ${name})
    add_test(NAME ${name} COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file})
    set_tests_properties(${name} PROPERTIES LABELS python TIMEOUT 600 ENVIRONMENT
      "PYTHONPATH=$<TARGET_FILE_DIR:coexplore_python>;PYTHONDONTWRITEBYTECODE=1;COEXPLORE_CLI=$<TARGET_FILE:coexplore_cli>;COEXPLORE_SOURCE_DIR=${PROJECT_SOURCE_DIR};COEXPLORE_BUILD_DIR=${PROJECT_BINARY_DIR};COEXPLORE_PYTHON_INSTALL_DIR=${COEXPLORE_PYTHON_INSTALL_DIR}")
  endforeach()
endif()
