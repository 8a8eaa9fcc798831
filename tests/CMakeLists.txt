find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests: one executable, every tests/unit/*.cc, with an MPI-aware main.
file(GLOB VBE_UNIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cc)
add_executable(vbe_unit_tests ${VBE_UNIT_SOURCES})
target_link_libraries(vbe_unit_tests vbe_core GTest::gtest)
deal_ii_setup_target(vbe_unit_tests)
gtest_discover_tests(vbe_unit_tests
  PROPERTIES LABELS unit
  DISCOVERY_TIMEOUT 60)

add_subdirectory(scenes)

# The parameter reference in doc/ is generated from the code: it must match.
add_test(NAME doc_parameter_reference_up_to_date
  COMMAND sh -c "'$<TARGET_FILE:vbe>' parameters --markdown | diff -u '${PROJECT_SOURCE_DIR}/doc/parameters.md' - > /dev/null || { echo 'doc/parameters.md is stale: run build/vbe parameters --markdown > doc/parameters.md'; exit 1; }")
set_tests_properties(doc_parameter_reference_up_to_date PROPERTIES LABELS unit)
add_subdirectory(solvers)
add_subdirectory(hard)
