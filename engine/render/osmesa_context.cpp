// OSMesa context provider, loaded at run time (dlopen) so that a machine
// without libosmesa6 still runs every other command, and `render` says what
// is missing.
#include "render/context.hpp"

#include <GL/osmesa.h>

#include <dlfcn.h>
#include <cstdlib>
#include <mutex>
#include <stdexcept>

namespace rosemotion::render {

namespace {

struct OsmesaLib {
    void* handle = nullptr;
    std::string error;
    OSMesaContext (*create_attribs)(const int*, OSMesaContext) = nullptr;
    GLboolean (*make_current)(OSMesaContext, void*, GLenum, GLsizei, GLsizei) = nullptr;
    void (*destroy)(OSMesaContext) = nullptr;
    void (*pixel_store)(GLint, GLint) = nullptr;
    OSMESAproc (*get_proc)(const char*) = nullptr;
};

// Process-wide: the library is loaded once and never unloaded (Mesa keeps
// threads and atexit handlers).
OsmesaLib& osmesa() {
    static OsmesaLib lib;
    static std::once_flag once;
    std::call_once(once, [] {
        const char* env = std::getenv("ROSEMOTION_OSMESA");
        std::string name = env && *env ? env : "libOSMesa.so.8";
        lib.handle = dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!lib.handle) {
            const char* e = dlerror();
            lib.error = "cannot load the OSMesa library " + name + " (" + (e ? e : "?") +
                        "); headless rendering needs Mesa's OSMesa: install the Debian package libosmesa6 "
                        "(scripts/setup.sh does)";
            return;
        }
        auto sym = [&](const char* s) {
            void* p = dlsym(lib.handle, s);
            if (!p && lib.error.empty()) lib.error = name + " has no " + s + " (not an OSMesa library?)";
            return p;
        };
        lib.create_attribs = reinterpret_cast<decltype(lib.create_attribs)>(sym("OSMesaCreateContextAttribs"));
        lib.make_current = reinterpret_cast<decltype(lib.make_current)>(sym("OSMesaMakeCurrent"));
        lib.destroy = reinterpret_cast<decltype(lib.destroy)>(sym("OSMesaDestroyContext"));
        lib.pixel_store = reinterpret_cast<decltype(lib.pixel_store)>(sym("OSMesaPixelStore"));
        lib.get_proc = reinterpret_cast<decltype(lib.get_proc)>(sym("OSMesaGetProcAddress"));
    });
    if (!lib.error.empty()) throw std::runtime_error(lib.error);
    return lib;
}

void* osmesa_proc(const char* name) { return reinterpret_cast<void*>(osmesa().get_proc(name)); }

}  // namespace

OsmesaContext::OsmesaContext(int width, int height) {
    OsmesaLib& lib = osmesa();
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           0,
                           OSMESA_STENCIL_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           3,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           3,
                           0};
    context_ = lib.create_attribs(attribs, nullptr);
    if (!context_)
        throw std::runtime_error(
            "OSMesa could not create an OpenGL 3.3 core context (Mesa too old, or built "
            "without a gallium driver such as llvmpipe?)");
    resize(width, height);
}

OsmesaContext::~OsmesaContext() {
    if (context_) osmesa().destroy(static_cast<OSMesaContext>(context_));
}

void OsmesaContext::resize(int width, int height) {
    if (width < 1 || height < 1 || width > 16384 || height > 16384)
        throw std::invalid_argument("OSMesa buffer size " + std::to_string(width) + "x" + std::to_string(height) +
                                    " is out of range (1..16384)");
    width_ = width;
    height_ = height;
    buffer_.assign(static_cast<std::size_t>(width) * height * 4, 0);
    make_current();
}

void OsmesaContext::make_current() {
    OsmesaLib& lib = osmesa();
    if (!lib.make_current(static_cast<OSMesaContext>(context_), buffer_.data(), GL_UNSIGNED_BYTE, width_, height_))
        throw std::runtime_error("OSMesaMakeCurrent failed for a " + std::to_string(width_) + "x" +
                                 std::to_string(height_) + " buffer");
    lib.pixel_store(OSMESA_Y_UP, 0);  // first buffer row = top of the picture, as PNG wants
}

GlProcLoader OsmesaContext::proc_loader() const { return &osmesa_proc; }

void OsmesaContext::finish() {
    auto fin = reinterpret_cast<void (*)()>(osmesa_proc("glFinish"));
    fin();
}

std::string OsmesaContext::description() const {
    using GetString = const unsigned char* (*)(unsigned);
    auto gs = reinterpret_cast<GetString>(osmesa_proc("glGetString"));
    auto str = [&](unsigned e) {
        const unsigned char* s = gs(e);
        return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
    };
    return "OSMesa, OpenGL " + str(GL_VERSION) + ", " + str(GL_RENDERER);
}

}  // namespace rosemotion::render
