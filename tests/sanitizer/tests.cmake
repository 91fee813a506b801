# The sanitizer build checks itself: a canary that leaks and overflows on purpose must be
# reported under the run's options (see canary.cpp). Nothing here exists in a normal build.
if(GP_SANITIZE)
  add_executable(gp_sanitizer_canary ${CMAKE_CURRENT_LIST_DIR}/canary.cpp)
  target_link_libraries(gp_sanitizer_canary PRIVATE gp_osmesa)
  add_test(NAME sanitizer.canary_is_reported
    COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/canary.sh $<TARGET_FILE:gp_sanitizer_canary>
            ${CMAKE_BINARY_DIR}/sanitizer-canary)
endif()
