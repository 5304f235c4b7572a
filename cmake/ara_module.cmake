include(GNUInstallDirs)  # CMAKE_INSTALL_INCLUDEDIR for the installed include directories

# ara_module(<name> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Defines the library ara_<name>, aliased ara::<name>, with headers in include/ara/<name>/.
function(ara_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(ara_${name} ${ARG_SOURCES})
  add_library(ara::${name} ALIAS ara_${name})
  set_target_properties(ara_${name} PROPERTIES EXPORT_NAME ${name})  # ara::<name> when installed, too
  target_include_directories(ara_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # The warnings are ours to build with, not an installed library's users' (a static library exports its private links).
  target_link_libraries(ara_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE $<BUILD_INTERFACE:ara_warnings> ${ARG_PRIVATE_DEPS})
  if(ARA_SANITIZE)
    target_link_options(ara_${name} INTERFACE -fsanitize=address,undefined)  # whoever links a sanitized library needs the runtimes
  endif()
endfunction()

# ara_test(<module> SOURCES ...): one GoogleTest binary per module, registered with ctest.
function(ara_test module)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(test_${module} ${ARG_SOURCES})
  target_link_libraries(test_${module} PRIVATE ara::${module} ${ARG_DEPS} ara_warnings GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_${module} PRIVATE ARA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60)
endfunction()
