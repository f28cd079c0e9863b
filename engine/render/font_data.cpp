// The label font (DejaVu Sans from Debian's fonts-dejavu-core; Bitstream
// Vera licence, see assets/README.md), embedded into the binary at build time
// so rendering needs no font file at run time.
#include "render/font.hpp"

__asm__(
    ".section .rodata\n"
    ".balign 16\n"
    ".global rosemotion_font_ttf_begin\n"
    "rosemotion_font_ttf_begin:\n"
    ".incbin \"" ROSEMOTION_FONT_FILE
    "\"\n"
    ".global rosemotion_font_ttf_end\n"
    "rosemotion_font_ttf_end:\n"
    ".byte 0\n"
    ".previous\n");

extern "C" const unsigned char rosemotion_font_ttf_begin[];
extern "C" const unsigned char rosemotion_font_ttf_end[];

namespace rosemotion::render {

const unsigned char* embedded_font_data(std::size_t& size) {
    size = static_cast<std::size_t>(rosemotion_font_ttf_end - rosemotion_font_ttf_begin);
    return rosemotion_font_ttf_begin;
}

}  // namespace rosemotion::render
