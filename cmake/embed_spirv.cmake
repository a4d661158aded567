# cmake -DSPV=in.spv -DOUT=out.cpp -DIDENT=name -P embed_spirv.cmake
# Writes the SPIR-V words as a C++ array (SPIR-V is a stream of little-endian 32-bit words).
file(READ ${SPV} hex HEX)
string(LENGTH "${hex}" hex_len)
math(EXPR rem "${hex_len} % 8")
if(hex_len EQUAL 0 OR NOT rem EQUAL 0)
  message(FATAL_ERROR "${SPV} is not a SPIR-V module (size is not a multiple of 4 bytes)")
endif()
string(REGEX REPLACE "([0-9a-f][0-9a-f])([0-9a-f][0-9a-f])([0-9a-f][0-9a-f])([0-9a-f][0-9a-f])"
       "0x\\4\\3\\2\\1u," words "${hex}")
string(REGEX REPLACE "((0x[0-9a-f]+u,){8})" "\\1\n" words "${words}")
math(EXPR word_count "${hex_len} / 8")
file(WRITE ${OUT}.tmp
"// Generated from ${SPV}; do not edit.\n#include <cstddef>\n#include <cstdint>\n\
namespace vkloco::shaders::generated {\n\
extern const std::uint32_t ${IDENT}[];\nextern const std::size_t ${IDENT}_words;\n\
const std::uint32_t ${IDENT}[] = {\n${words}\n};\n\
const std::size_t ${IDENT}_words = ${word_count};\n}\n")
file(RENAME ${OUT}.tmp ${OUT})
