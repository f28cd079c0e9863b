// The OpenGL 3.3 core functions the renderer uses, as a table of function
// pointers filled through a proc-address loader the context provider hands
// over (OSMesaGetProcAddress, glfwGetProcAddress, ...). The renderer never
// links libGL and never creates a context (docs/README.md 3.1).
//
// Types and enums come from Debian's <GL/glcorearb.h>; the table itself is
// ours: one X-macro list, so adding a function is one line.
#pragma once

#include <GL/glcorearb.h>

#include <string>

namespace rosemotion::render {

/// A proc-address loader: returns the address of a GL function by its name
/// ("glDrawArrays"), or null. Valid for the context that is current.
using GlProcLoader = void* (*)(const char* name);

#define ROSEMOTION_GL_FUNCTIONS(X)                                             \
    X(PFNGLGETSTRINGPROC, GetString)                                           \
    X(PFNGLGETERRORPROC, GetError)                                             \
    X(PFNGLGETINTEGERVPROC, GetIntegerv)                                       \
    X(PFNGLGETFLOATVPROC, GetFloatv)                                           \
    X(PFNGLGETBOOLEANVPROC, GetBooleanv)                                       \
    X(PFNGLISENABLEDPROC, IsEnabled)                                           \
    X(PFNGLENABLEPROC, Enable)                                                 \
    X(PFNGLDISABLEPROC, Disable)                                               \
    X(PFNGLVIEWPORTPROC, Viewport)                                             \
    X(PFNGLSCISSORPROC, Scissor)                                               \
    X(PFNGLCLEARCOLORPROC, ClearColor)                                         \
    X(PFNGLCLEARDEPTHPROC, ClearDepth)                                         \
    X(PFNGLCLEARPROC, Clear)                                                   \
    X(PFNGLCOLORMASKPROC, ColorMask)                                           \
    X(PFNGLDEPTHMASKPROC, DepthMask)                                           \
    X(PFNGLDEPTHFUNCPROC, DepthFunc)                                           \
    X(PFNGLBLENDFUNCSEPARATEPROC, BlendFuncSeparate)                           \
    X(PFNGLBLENDEQUATIONSEPARATEPROC, BlendEquationSeparate)                   \
    X(PFNGLBLENDCOLORPROC, BlendColor)                                         \
    X(PFNGLPOLYGONMODEPROC, PolygonMode)                                       \
    X(PFNGLPIXELSTOREIPROC, PixelStorei)                                       \
    X(PFNGLREADPIXELSPROC, ReadPixels)                                         \
    X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                               \
    X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                               \
    X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                         \
    X(PFNGLGENBUFFERSPROC, GenBuffers)                                         \
    X(PFNGLBINDBUFFERPROC, BindBuffer)                                         \
    X(PFNGLBUFFERDATAPROC, BufferData)                                         \
    X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                                   \
    X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)                       \
    X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)               \
    X(PFNGLVERTEXATTRIBDIVISORPROC, VertexAttribDivisor)                       \
    X(PFNGLDRAWARRAYSPROC, DrawArrays)                                         \
    X(PFNGLDRAWARRAYSINSTANCEDPROC, DrawArraysInstanced)                       \
    X(PFNGLCREATESHADERPROC, CreateShader)                                     \
    X(PFNGLSHADERSOURCEPROC, ShaderSource)                                     \
    X(PFNGLCOMPILESHADERPROC, CompileShader)                                   \
    X(PFNGLGETSHADERIVPROC, GetShaderiv)                                       \
    X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                             \
    X(PFNGLDELETESHADERPROC, DeleteShader)                                     \
    X(PFNGLCREATEPROGRAMPROC, CreateProgram)                                   \
    X(PFNGLATTACHSHADERPROC, AttachShader)                                     \
    X(PFNGLDETACHSHADERPROC, DetachShader)                                     \
    X(PFNGLLINKPROGRAMPROC, LinkProgram)                                       \
    X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                                     \
    X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                           \
    X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                                   \
    X(PFNGLUSEPROGRAMPROC, UseProgram)                                         \
    X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                         \
    X(PFNGLGETACTIVEUNIFORMPROC, GetActiveUniform)                             \
    X(PFNGLUNIFORM1IPROC, Uniform1i)                                           \
    X(PFNGLUNIFORM1FPROC, Uniform1f)                                           \
    X(PFNGLUNIFORM2FPROC, Uniform2f)                                           \
    X(PFNGLUNIFORM3FPROC, Uniform3f)                                           \
    X(PFNGLUNIFORM4FPROC, Uniform4f)                                           \
    X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)                             \
    X(PFNGLGENTEXTURESPROC, GenTextures)                                       \
    X(PFNGLBINDTEXTUREPROC, BindTexture)                                       \
    X(PFNGLACTIVETEXTUREPROC, ActiveTexture)                                   \
    X(PFNGLTEXIMAGE2DPROC, TexImage2D)                                         \
    X(PFNGLTEXPARAMETERIPROC, TexParameteri)                                   \
    X(PFNGLDELETETEXTURESPROC, DeleteTextures)                                 \
    X(PFNGLBINDSAMPLERPROC, BindSampler)                                       \
    X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                               \
    X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                               \
    X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer)               \
    X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)                 \
    X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)                         \
    X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers)                             \
    X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer)                             \
    X(PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC, RenderbufferStorageMultisample) \
    X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)                       \
    /* used by Dear ImGui's OpenGL3 backend and the editor's viewport */       \
    X(PFNGLBLENDEQUATIONPROC, BlendEquation)                                   \
    X(PFNGLBUFFERSUBDATAPROC, BufferSubData)                                   \
    X(PFNGLDRAWELEMENTSPROC, DrawElements)                                     \
    X(PFNGLDRAWELEMENTSBASEVERTEXPROC, DrawElementsBaseVertex)                 \
    X(PFNGLGETATTRIBLOCATIONPROC, GetAttribLocation)                           \
    X(PFNGLGETSTRINGIPROC, GetStringi)                                         \
    X(PFNGLFRAMEBUFFERTEXTURE2DPROC, FramebufferTexture2D)                     \
    X(PFNGLFINISHPROC, Finish)                                                 \
    X(PFNGLBLITFRAMEBUFFERPROC, BlitFramebuffer)

/// The function table. Members are named without the "gl" prefix:
/// `gl.DrawArrays(...)` calls glDrawArrays of the context it was loaded for.
struct GlApi {
#define ROSEMOTION_GL_MEMBER(type, name) type name = nullptr;
    ROSEMOTION_GL_FUNCTIONS(ROSEMOTION_GL_MEMBER)
#undef ROSEMOTION_GL_MEMBER

    /// Fills every entry through `loader`. Throws std::runtime_error naming
    /// every function the loader did not give.
    void load(GlProcLoader loader);
};

/// "GL_INVALID_ENUM" etc. for a glGetError value.
std::string gl_error_name(GLenum error);

}  // namespace rosemotion::render
