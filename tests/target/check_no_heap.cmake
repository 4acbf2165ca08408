# SPDX-License-Identifier: Apache-2.0
# Fails if a linked image contains an allocator: malloc, free, realloc, calloc, _sbrk, operator new / delete.
foreach(image IN LISTS IMAGES)
  execute_process(COMMAND ${NM} -C ${image} OUTPUT_VARIABLE symbols RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NM} failed on ${image}")
  endif()
  string(REGEX MATCHALL "[ \t][TtWw] (_?_?malloc|free|realloc|calloc|_sbrk|_sbrk_r|_malloc_r|_free_r|operator new[^\n]*|operator delete[^\n]*)\n" found "${symbols}")
  if(found)
    message(FATAL_ERROR "${image} links an allocator:${found}")
  endif()
  message(STATUS "${image}: no allocator linked")
endforeach()
