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
