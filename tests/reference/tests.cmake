# The reference renderer's tests live in unit/ and gl/ (reference_*_test.cpp); both test
# binaries link the library.
target_link_libraries(gp_unit_tests PRIVATE gp_reference)
target_link_libraries(gp_gl_tests PRIVATE gp_reference)
