# The installable package (issue 15): cmake --install into a fresh prefix and a run of the
# installed binaries with the source tree out of sight. Domain 58.
add_test(NAME package.install_run
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_run.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR} 58)
set_tests_properties(package.install_run PROPERTIES LABELS package TIMEOUT 180 SKIP_RETURN_CODE 77)
# The .deb in a clean Debian root (downloads: label deb, not in scripts/test's default run).
add_test(NAME package.deb_clean_root COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deb_clean_root.sh ${CMAKE_BINARY_DIR} 58)
set_tests_properties(package.deb_clean_root PROPERTIES LABELS "package;deb" TIMEOUT 900 SKIP_RETURN_CODE 77
                     RESOURCE_LOCK domain_58)
set_tests_properties(package.install_run PROPERTIES RESOURCE_LOCK domain_58)
# A controller plugin built out of tree against the installed package (docs/controllers.md).
add_test(NAME package.out_of_tree_controller
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree_controller.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(package.out_of_tree_controller PROPERTIES LABELS package TIMEOUT 300 SKIP_RETURN_CODE 77)
