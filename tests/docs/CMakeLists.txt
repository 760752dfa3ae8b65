# Every nanoteleop example of README.md, docs/ and experiments/ runs as written (check_doc_examples.py).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME docs.examples
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_doc_examples.py ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:nanoteleop>)
set_tests_properties(docs.examples PROPERTIES LABELS docs TIMEOUT 600)

# The checker must be able to fail: a page whose example exits non-zero, and a transcript whose documented refusal
# is not what the program says.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/failing_example.md
  "```sh\nbuild/apps/nanoteleop forces --set tip.radius=\"-1 nm\"\n```\n")
add_test(NAME docs.examples_detects_failure
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_doc_examples.py ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:nanoteleop> ${CMAKE_CURRENT_BINARY_DIR}/failing_example.md)
set_tests_properties(docs.examples_detects_failure PROPERTIES LABELS docs WILL_FAIL TRUE)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/stale_refusal.md
  "```\n$ nanoteleop forces --set tip.radius=\"-1 nm\"\nnanoteleop: error: a message the program does not print\n```\n")
add_test(NAME docs.examples_detects_stale_refusal
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_doc_examples.py ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:nanoteleop> ${CMAKE_CURRENT_BINARY_DIR}/stale_refusal.md)
set_tests_properties(docs.examples_detects_stale_refusal PROPERTIES LABELS docs WILL_FAIL TRUE)
