# The docs' generators (tools/results, tools/figures) on small fixtures, and the links
# of README.md and docs/: plain Python, no build product needed.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(DOCS_WORK ${CMAKE_CURRENT_BINARY_DIR}/work)
foreach(check results figures links)
  add_test(NAME docs.${check}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_docs.py ${check} ${PROJECT_SOURCE_DIR}
                   ${DOCS_WORK}/${check})
  set_tests_properties(docs.${check} PROPERTIES LABELS docs)
endforeach()
