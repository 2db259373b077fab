# tests/api: besides the cmocka programs (test_*.c, added by the parent),
#  - api_symbols: the shared library exports exactly the VL_API names of the
#    public headers (nm -D --defined-only), nothing more, nothing less;
#  - api_headers_c, api_headers_cxx: the public headers compile on their own
#    as strict C11 and as C++11 and the programs link and run against the
#    shared library.
set(api_headers ${PROJECT_SOURCE_DIR}/include/vlib.h ${PROJECT_SOURCE_DIR}/include/vlu.h)

if(CMAKE_NM)
  add_test(NAME api_symbols
    COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:vlib_shared> -DNM=${CMAKE_NM}
            "-DHEADERS=${api_headers}" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.cmake)
  set_tests_properties(api_symbols PROPERTIES LABELS api)
else()
  message(WARNING "vlib: no nm found: the exported-symbols test is left out")
endif()

add_executable(api_headers_c headers_c.c)
set_target_properties(api_headers_c PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(api_headers_c PRIVATE ${VLIB_WARNINGS} -pedantic-errors)
target_link_libraries(api_headers_c PRIVATE vlib_shared)

add_executable(api_headers_cxx headers_cxx.cpp)
set_target_properties(api_headers_cxx PROPERTIES CXX_STANDARD 11 CXX_STANDARD_REQUIRED ON
  CXX_EXTENSIONS OFF)
# the C-only warnings of VLIB_WARNINGS do not apply to C++
target_compile_options(api_headers_cxx PRIVATE -Wall -Wextra -Wshadow -pedantic-errors
  $<$<BOOL:${VLIB_WERROR}>:-Werror>)
target_link_libraries(api_headers_cxx PRIVATE vlib_shared)

foreach(t api_headers_c api_headers_cxx)
  add_test(NAME ${t} COMMAND ${t})
  set_tests_properties(${t} PROPERTIES LABELS api)
endforeach()
