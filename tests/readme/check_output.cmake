# Runs PROGRAM and compares what it prints with the block in EXPECTED (the
# README's "It prints" block): the README shows what the code prints.
execute_process(COMMAND ${PROGRAM} OUTPUT_VARIABLE out RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${PROGRAM} exited with ${rc}:\n${out}")
endif()
file(READ ${EXPECTED} expected)
if(NOT out STREQUAL expected)
  message(FATAL_ERROR "the README's printed block differs from what the program prints:\n--- README\n${expected}--- program\n${out}")
endif()
