# Invoked by comot_embed_file: writes OUTPUT as a byte array holding INPUT.
file(READ "${INPUT}" hex HEX)
string(LENGTH "${hex}" hex_length)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
math(EXPR size "${hex_length} / 2")
file(WRITE "${OUTPUT}"
  "#include <string_view>\n"
  "namespace comot::embedded {\n"
  "static const unsigned char k${SYMBOL}[] = {${bytes} 0};\n"
  "std::string_view ${SYMBOL}() {\n"
  "  return {reinterpret_cast<const char*>(k${SYMBOL}), ${size}};\n"
  "}\n"
  "}  // namespace comot::embedded\n")
