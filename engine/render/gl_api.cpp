#include "render/gl_api.hpp"

#include <cstdio>
#include <stdexcept>

namespace rosemotion::render {

void GlApi::load(GlProcLoader loader) {
    if (!loader) throw std::runtime_error("no GL proc-address loader was given");
    std::string missing;
#define ROSEMOTION_GL_LOAD(type, name)                 \
    name = reinterpret_cast<type>(loader("gl" #name)); \
    if (!name) missing += (missing.empty() ? "" : ", ") + std::string("gl" #name);
    ROSEMOTION_GL_FUNCTIONS(ROSEMOTION_GL_LOAD)
#undef ROSEMOTION_GL_LOAD
    if (!missing.empty())
        throw std::runtime_error("the GL context does not provide " + missing + " (OpenGL 3.3 core is required)");
}

std::string gl_error_name(GLenum e) {
    switch (e) {
        case GL_NO_ERROR:
            return "GL_NO_ERROR";
        case GL_INVALID_ENUM:
            return "GL_INVALID_ENUM";
        case GL_INVALID_VALUE:
            return "GL_INVALID_VALUE";
        case GL_INVALID_OPERATION:
            return "GL_INVALID_OPERATION";
        case GL_INVALID_FRAMEBUFFER_OPERATION:
            return "GL_INVALID_FRAMEBUFFER_OPERATION";
        case GL_OUT_OF_MEMORY:
            return "GL_OUT_OF_MEMORY";
        default:
            return "GL error 0x" + [e] {
                char b[16];
                std::snprintf(b, sizeof b, "%04X", e);
                return std::string(b);
            }();
    }
}

}  // namespace rosemotion::render
