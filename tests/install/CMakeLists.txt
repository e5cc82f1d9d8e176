# install.outside_project: the installed package works from a project outside the tree
# (outside_project_test.py says what it checks).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME install.outside_project
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/outside_project_test.py
                 --build ${CMAKE_BINARY_DIR} --project ${CMAKE_CURRENT_SOURCE_DIR}/outside_project
                 --work ${CMAKE_CURRENT_BINARY_DIR}/outside_project
                 --sim $<TARGET_FILE:canyon-sim> --offline $<TARGET_FILE:canyon-offline>)
set_tests_properties(install.outside_project PROPERTIES LABELS install TIMEOUT 600)
