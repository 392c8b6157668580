# The dependency rule app → ui → devices → core, checked on the sources.
add_test(NAME unit.layering
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)
set_tests_properties(unit.layering PROPERTIES LABELS unit)
