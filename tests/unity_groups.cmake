# SPDX-License-Identifier: Apache-2.0
# Unity groups of a test program: the test files of a group compile as one translation unit, so each firmware
# template they share is instantiated and optimised once per group instead of once per file. The generated unit
# includes every header the group's files include first, then each file inside an anonymous namespace within one of
# its own: the files' helpers (the same names in several files) stay apart, and a file keeps its own __FILE__.
# CppUTest's harness comes first with its `new` macro undefined, since headers of the group follow it; the macro is
# back before the files (MemoryLeakDetectorNewMacros.h), so CppUTest finds a test's leaks as in a file of its own.
# The files stay in the target's sources as headers only (the TEST_GROUP scan and IDEs still see them).

# ntoa_unity_group(TARGET GROUP FILE...): FILE relative to the current source directory.
function(ntoa_unity_group target group)
  set(hoisted "")
  set(bodies "")
  set(index 0)
  foreach(file IN LISTS ARGN)
    set(path ${CMAKE_CURRENT_SOURCE_DIR}/${file})
    get_filename_component(dir ${path} DIRECTORY)
    file(STRINGS ${path} includes REGEX "^#include ")
    foreach(line IN LISTS includes)
      # A quoted include found beside the file is written with its full path (the unit lives in the build tree).
      if(line MATCHES "^#include \"([^\"]+)\"")
        set(name ${CMAKE_MATCH_1})
        if(EXISTS ${dir}/${name})
          set(line "#include \"${dir}/${name}\"")
        endif()
      endif()
      string(FIND "${hoisted}" "${line}\n" found)
      if(found EQUAL -1)
        string(APPEND hoisted "${line}\n")
      endif()
    endforeach()
    math(EXPR index "${index} + 1")
    string(APPEND bodies "namespace ntoa_unity_${group}_${index} {\nnamespace {\n#include \"${path}\"\n}\n}\n")
    set_source_files_properties(${file} PROPERTIES HEADER_FILE_ONLY ON)
  endforeach()
  set(unit ${CMAKE_CURRENT_BINARY_DIR}/unity/${target}_${group}.cpp)
  file(CONFIGURE OUTPUT ${unit} CONTENT "// Generated (tests/unity_groups.cmake): the ${group} group of ${target}.
#include <CppUTest/TestHarness.h>
#undef new
${hoisted}#include <CppUTest/MemoryLeakDetectorNewMacros.h>
${bodies}" @ONLY)
  target_sources(${target} PRIVATE ${unit})
endfunction()
