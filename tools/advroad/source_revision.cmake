# Writes source_revision.cpp, the revision of the source tree the advroad programs are
# built from (provenance.hpp), by tools/docblock.py's rule, so that the programs'
# outputs and tools/figures' run.json name a tree alike. Run at every build; the file
# is rewritten only when the revision changed, so an unchanged tree rebuilds nothing.
#   cmake -DPYTHON=python3 -DDOCBLOCK=tools/docblock.py -DOUT=source_revision.cpp -P source_revision.cmake
foreach(var DOCBLOCK OUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "source_revision.cmake needs -D${var}=...")
  endif()
endforeach()
set(revision "unknown (no python3 to ask git)")
if(PYTHON)
  execute_process(COMMAND ${PYTHON} ${DOCBLOCK} source-tree OUTPUT_VARIABLE text RESULT_VARIABLE rc
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(rc EQUAL 0 AND NOT text STREQUAL "")
    set(revision "${text}")
  else()
    set(revision "unknown (tools/docblock.py source-tree failed)")
  endif()
endif()
string(REPLACE "\\" "\\\\" revision "${revision}")
string(REPLACE "\"" "\\\"" revision "${revision}")
set(text "// Written by source_revision.cmake at build time (tools/docblock.py source-tree).
#include \"provenance.hpp\"

const char* advroad::cli::source_revision() { return \"${revision}\"; }
")
set(old "")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()
