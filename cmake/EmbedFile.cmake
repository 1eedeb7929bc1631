# Writes OUT: a C++ file defining `const char* const NS::IDENT` holding the bytes of IN.
file(READ "${IN}" content)
string(FIND "${content}" ")penumbra\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${IN} contains the raw-string delimiter")
endif()
file(WRITE "${OUT}.tmp" "// Generated from ${IN}; do not edit.\nnamespace ${NS} {\nextern const char* const ${IDENT};\nconst char* const ${IDENT} = R\"penumbra(${content})penumbra\";\n}\n")
file(RENAME "${OUT}.tmp" "${OUT}")
