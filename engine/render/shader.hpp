// Shader programs: built from the files of shaders/ (embedded at build
// time), with the full compile or link log in the error on failure, and a
// checking mode for the shader interface: every uniform the C++ side sets
// must exist in the linked program with that type, and every active uniform
// must have been set before a draw (the GL itself silently ignores a
// misspelt uniform name).
#pragma once

#include "render/gl_api.hpp"

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace rosemotion::render {

/// A shader stage source: file name (for messages) and text.
struct ShaderSource {
    std::string file;
    std::string text;
};

/// The source of a file of shaders/ as embedded at build time. Throws
/// std::runtime_error for an unknown name.
ShaderSource embedded_shader(const std::string& file);

/// Compile or link failure. what() holds the file name(s), the stage and the
/// driver's log in full.
class ShaderError : public std::runtime_error {
public:
    ShaderError(std::string stage, std::string files, std::string log);
    const std::string& stage() const { return stage_; }  ///< "vertex", "fragment" or "link"
    const std::string& files() const { return files_; }
    const std::string& log() const { return log_; }

private:
    std::string stage_, files_, log_;
};

class ShaderProgram {
public:
    /// Compiles and links; throws ShaderError. The context must be current.
    ShaderProgram(const GlApi& gl, const ShaderSource& vertex, const ShaderSource& fragment, bool checking);
    ~ShaderProgram();
    ShaderProgram(const ShaderProgram&) = delete;
    ShaderProgram& operator=(const ShaderProgram&) = delete;

    GLuint id() const { return id_; }
    const std::string& name() const { return name_; }
    void use() const;

    void set(const char* name, int v);
    void set(const char* name, float v);
    void set(const char* name, float x, float y);
    void set(const char* name, float x, float y, float z);
    void set(const char* name, float x, float y, float z, float w);
    void set_matrix(const char* name, const float* column_major4x4);

    /// Checking mode: records active uniforms not yet set; call before a draw.
    void check_ready();
    /// What checking found so far ("impostor: u_foo is not an active uniform", ...).
    const std::vector<std::string>& problems() const { return problems_; }
    /// The linked program's active uniforms, name -> GL type.
    std::map<std::string, GLenum> active_uniforms() const;

private:
    struct Uniform {
        GLint location = -1;
        GLenum type = 0;
        bool set = false;
    };
    Uniform* find(const char* name, GLenum type);

    const GlApi& gl_;
    GLuint id_ = 0;
    std::string name_;
    bool checking_ = false;
    std::map<std::string, Uniform, std::less<>> uniforms_;
    std::vector<std::string> problems_;
};

}  // namespace rosemotion::render
