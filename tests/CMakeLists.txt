find_package(GTest REQUIRED)

if(KERF_BUILD_TESTS)
  add_subdirectory(unit)
endif()
if(KERF_BUILD_BENCH)
  add_subdirectory(bench)
endif()
