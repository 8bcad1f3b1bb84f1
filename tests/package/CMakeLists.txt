# The package tests live in package_test.cmake (tests/CMakeLists.txt includes it when this
# file exists); this file lets the directory also be used with add_subdirectory(package).
include(${CMAKE_CURRENT_LIST_DIR}/package_test.cmake)
