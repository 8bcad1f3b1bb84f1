# Package tests: install this build into a scratch prefix, then configure, build and run a
# downstream project (consumer/) against it with find_package(omnidwa 0.1), and check that
# asking for an incompatible version (9.0) fails. Chained with ctest fixtures, so
# `ctest -R package.run` runs the whole chain. Included from tests/CMakeLists.txt.
set(_pkg_prefix ${CMAKE_BINARY_DIR}/package-prefix)
set(_pkg_consumer_src ${CMAKE_CURRENT_LIST_DIR}/consumer)
set(_pkg_consumer_bin ${CMAKE_BINARY_DIR}/package-consumer)
set(_pkg_args
  -G ${CMAKE_GENERATOR}
  -DCMAKE_PREFIX_PATH=${_pkg_prefix}
  -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
  -DOMNIDWA_CONSUMER_EXPECTED_PREFIX=${_pkg_prefix})
if(CMAKE_GENERATOR_PLATFORM)
  list(APPEND _pkg_args -A ${CMAKE_GENERATOR_PLATFORM})
endif()
if(CMAKE_GENERATOR_TOOLSET)
  list(APPEND _pkg_args -T ${CMAKE_GENERATOR_TOOLSET})
endif()
if(CMAKE_CONFIGURATION_TYPES)
  set(_pkg_exe ${_pkg_consumer_bin}/$<CONFIG>/omnidwa_consumer)
else()
  list(APPEND _pkg_args -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE})
  set(_pkg_exe ${_pkg_consumer_bin}/omnidwa_consumer)
endif()
if(OMNIDWA_SANITIZE)
  # The installed static libraries are instrumented: the consumer must link the runtimes.
  list(APPEND _pkg_args "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined")
endif()

add_test(NAME package.install
  COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${_pkg_prefix} --config $<CONFIG>)
add_test(NAME package.configure
  COMMAND ${CMAKE_COMMAND} --fresh -S ${_pkg_consumer_src} -B ${_pkg_consumer_bin} ${_pkg_args})
add_test(NAME package.build
  COMMAND ${CMAKE_COMMAND} --build ${_pkg_consumer_bin} --config $<CONFIG>)
add_test(NAME package.run COMMAND ${_pkg_exe})
# SameMinorVersion: a consumer that needs 9.0 must be refused. (package.configure runs the
# same consumer with 0.1, so this test cannot pass merely because the consumer is broken.)
add_test(NAME package.version_mismatch
  COMMAND ${CMAKE_COMMAND} --fresh -S ${_pkg_consumer_src} -B ${_pkg_consumer_bin}-9.0 ${_pkg_args}
    -DOMNIDWA_CONSUMER_REQUIRES=9.0)

set_tests_properties(package.install PROPERTIES FIXTURES_SETUP omnidwa_pkg_installed)
set_tests_properties(package.configure PROPERTIES
  FIXTURES_REQUIRED omnidwa_pkg_installed FIXTURES_SETUP omnidwa_pkg_configured)
set_tests_properties(package.build PROPERTIES
  FIXTURES_REQUIRED "omnidwa_pkg_installed;omnidwa_pkg_configured" FIXTURES_SETUP omnidwa_pkg_built)
set_tests_properties(package.run PROPERTIES
  FIXTURES_REQUIRED "omnidwa_pkg_installed;omnidwa_pkg_configured;omnidwa_pkg_built")
set_tests_properties(package.version_mismatch PROPERTIES
  FIXTURES_REQUIRED "omnidwa_pkg_installed;omnidwa_pkg_configured" WILL_FAIL TRUE)
set_tests_properties(package.install package.configure package.build package.run
  package.version_mismatch PROPERTIES LABELS package RESOURCE_LOCK omnidwa_package_prefix)
