# Every documented command is a test: docs_table checks tests/docs/expectations.json against the
# pages (a new page, block or changed command without its entry fails); docs_<page> runs one page's
# commands in a scratch folder and checks their exit statuses (tests/docs/doc_commands.py).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(_doc_commands ${CMAKE_CURRENT_SOURCE_DIR}/doc_commands.py)
add_test(NAME docs_table COMMAND Python3::Interpreter ${_doc_commands} ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} --check)
set_tests_properties(docs_table PROPERTIES LABELS docs)
file(GLOB _doc_pages RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/docs/*.md ${PROJECT_SOURCE_DIR}/docs/tools/*.md
  ${PROJECT_SOURCE_DIR}/data/README.md ${PROJECT_SOURCE_DIR}/data/*/README.md)
foreach(page ${_doc_pages})
  string(REGEX REPLACE "\\.md$" "" _name ${page})
  string(REGEX REPLACE "[/.]" "_" _name ${_name})
  add_test(NAME docs_${_name} COMMAND Python3::Interpreter ${_doc_commands} ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} --run ${page})
  set_tests_properties(docs_${_name} PROPERTIES LABELS docs)
endforeach()
add_test(NAME docs_selftest COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/doc_commands_selftest.py)
set_tests_properties(docs_selftest PROPERTIES LABELS docs)
# Comments describe the code as it is: no date and no tracker reference in the code files
# (tests/docs/no_history_in_code.py; the history goes to docs/decisions.md).
add_test(NAME no_history_in_code COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/no_history_in_code.py ${PROJECT_SOURCE_DIR})
set_tests_properties(no_history_in_code PROPERTIES LABELS docs)
# The generated parts of docs/tools/<tool>.md (header, options, output) match the tools' --help and
# main.cpp headers: docs/make_tool_pages --check (run docs/make_tool_pages to update them).
add_test(NAME docs_tool_pages COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/docs/make_tool_pages --check ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(docs_tool_pages PROPERTIES LABELS docs)
