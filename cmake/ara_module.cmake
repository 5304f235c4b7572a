# ara_module(<name> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Defines the library ara_<name>, aliased ara::<name>, with headers in include/ara/<name>/.
function(ara_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(ara_${name} ${ARG_SOURCES})
  add_library(ara::${name} ALIAS ara_${name})
  target_include_directories(ara_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(ara_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ara_warnings ${ARG_PRIVATE_DEPS})
endfunction()

# ara_test(<module> SOURCES ...): one GoogleTest binary per module, registered with ctest.
function(ara_test module)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(test_${module} ${ARG_SOURCES})
  target_link_libraries(test_${module} PRIVATE ara::${module} ${ARG_DEPS} ara_warnings GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_${module} PRIVATE ARA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60)
endfunction()
