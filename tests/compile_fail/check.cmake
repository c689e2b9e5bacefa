# Runs one compile-fail test: SOURCE must compile with -DKEELER_CORRECT
# (the correct use) and must fail without it, with a message matching
# EXPECT (the misuse is caught, and for the stated reason).
# -D CXX=... -D SOURCE=... -D EXPECT=... -D INCLUDES="a;b;c"
set(flags -std=c++20 -fsyntax-only)
foreach(dir IN LISTS INCLUDES)
  if(NOT dir STREQUAL "/usr/include" AND NOT dir STREQUAL "")  # the compiler's own: -isystem would break include_next
    list(APPEND flags -isystem ${dir})
  endif()
endforeach()
execute_process(COMMAND ${CXX} ${flags} -DKEELER_CORRECT ${SOURCE}
                RESULT_VARIABLE ok_rc OUTPUT_VARIABLE ok_out ERROR_VARIABLE ok_err)
if(NOT ok_rc EQUAL 0)
  message(FATAL_ERROR "the correct use in ${SOURCE} does not compile:\n${ok_err}")
endif()
execute_process(COMMAND ${CXX} ${flags} ${SOURCE}
                RESULT_VARIABLE bad_rc OUTPUT_VARIABLE bad_out ERROR_VARIABLE bad_err)
if(bad_rc EQUAL 0)
  message(FATAL_ERROR "the misuse in ${SOURCE} compiles; it must not")
endif()
if(NOT bad_err MATCHES "${EXPECT}")
  message(FATAL_ERROR "the misuse in ${SOURCE} fails, but without the message '${EXPECT}':\n${bad_err}")
endif()
message(STATUS "refused as expected: ${EXPECT}")
