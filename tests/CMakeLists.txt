find_package(Catch2 2 REQUIRED CONFIG)
include(Catch)
file(GLOB catlas_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(catlas_tests ${catlas_test_sources})
target_compile_options(catlas_tests PRIVATE ${catlas_warnings})
target_link_libraries(catlas_tests PRIVATE catlas::catlas Catch2::Catch2)
target_compile_definitions(catlas_tests PRIVATE
  CATLAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
catch_discover_tests(catlas_tests
  PROPERTIES ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
