# deal.II-style tests: *.cc unit tests write "output"; *.prm scenes run with the valvefsi
# executable and their screen output is compared. numdiff compares against *.output.
set(TEST_LIBRARIES valvefsi_lib)
set(TEST_TARGET valvefsi)
include_directories(${CMAKE_CURRENT_SOURCE_DIR})

# tests that drive the executable (bad input) find it here
add_compile_definitions(VALVEFSI_EXECUTABLE="$<TARGET_FILE:valvefsi>"
                        VALVEFSI_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
deal_ii_pickup_tests()

# every C++ file formatted by clang-format (.clang-format of the repository)
add_test(NAME format_check COMMAND ${CMAKE_SOURCE_DIR}/scripts/check-format)

# deal.II 9.4 orders the variants of one test (they share one executable) only when the
# serial variant is registered first; ours are picked up in file-name order, where
# 'name.mpirun=2.output' comes before 'name.output', so 'ctest -j2' could link the same
# executable twice at once (a "BUILD failed" seen in a fresh-clone CI). Run every mpirun
# variant after its serial twin instead.
get_property(_valvefsi_tests DIRECTORY PROPERTY TESTS)
foreach(_test ${_valvefsi_tests})
  if(_test MATCHES "^(.*)\\.mpirun=[0-9]+\\.([a-z]+)$")
    set(_twin "${CMAKE_MATCH_1}.${CMAKE_MATCH_2}")
    if(_twin IN_LIST _valvefsi_tests)
      set_tests_properties(${_test} PROPERTIES DEPENDS ${_twin})
    endif()
  endif()
endforeach()
