# The installed package as a user meets it: `cmake --install` into a fresh prefix, then a
# program outside the tree (consumer/) found, built and run against it, and the installed
# vkloco reading its assets from the prefix.
add_test(NAME install.ConsumerBuildsAgainstTheInstalledPackage
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/prefix
                 -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DCONSUMER_BUILD=${CMAKE_CURRENT_BINARY_DIR}/consumer
                 -DGENERATOR=${CMAKE_GENERATOR} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 "-DLINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_install.cmake)
set_tests_properties(install.ConsumerBuildsAgainstTheInstalledPackage PROPERTIES
  LABELS install TIMEOUT 300 ENVIRONMENT "VKLOCO_VALIDATION=1;LP_NUM_THREADS=2")
