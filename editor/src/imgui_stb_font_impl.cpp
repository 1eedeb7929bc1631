// stb_rect_pack and stb_truetype implementations for Debian's libimgui.a, which is built against
// the system stb headers (the "+ds" package drops imgui's bundled copies) and leaves these symbols
// to the program. Only the font/atlas parts: stb_image stays in penumbra_stb_impl alone.
#define STB_RECT_PACK_IMPLEMENTATION
#include <stb_rect_pack.h>
#define STB_TRUETYPE_IMPLEMENTATION
#include <stb_truetype.h>
