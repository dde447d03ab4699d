# SPDX-License-Identifier: Apache-2.0
# Writes OUT, a C++ file defining semap::web::kPageHtml as the text of IN
# (a raw string literal), so the page ships inside the binary.
file(READ "${IN}" page)
string(FIND "${page}" ")semap_page\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${IN} contains the raw string's end marker")
endif()
file(WRITE "${OUT}.tmp"
  "// Generated from web/page.html by web/embed_page.cmake.\n"
  "namespace semap::web {\n"
  "extern const char kPageHtml[];\n"
  "const char kPageHtml[] = R\"semap_page(${page})semap_page\";\n"
  "}  // namespace semap::web\n")
file(RENAME "${OUT}.tmp" "${OUT}")
