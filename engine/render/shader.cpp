#include "render/shader.hpp"

#include "render/shader_sources.hpp"

#include <algorithm>

namespace rosemotion::render {

ShaderSource embedded_shader(const std::string& file) {
    const EmbeddedShader* s = find_embedded_shader(file.c_str());
    if (!s) throw std::runtime_error("no shader named " + file + " was embedded (is it in shaders/?)");
    return {file, s->text};
}

ShaderError::ShaderError(std::string stage, std::string files, std::string log)
    : std::runtime_error(stage == "link" ? "shader program " + files + " failed to link:\n" + log
                                         : "shader " + files + " (" + stage + ") failed to compile:\n" + log),
      stage_(std::move(stage)),
      files_(std::move(files)),
      log_(std::move(log)) {}

namespace {

GLuint compile(const GlApi& gl, GLenum type, const ShaderSource& src) {
    GLuint s = gl.CreateShader(type);
    const char* text = src.text.c_str();
    gl.ShaderSource(s, 1, &text, nullptr);
    gl.CompileShader(s);
    GLint ok = 0, len = 0;
    gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        gl.GetShaderiv(s, GL_INFO_LOG_LENGTH, &len);
        std::string log(static_cast<std::size_t>(std::max(len, 1)), '\0');
        gl.GetShaderInfoLog(s, len, nullptr, log.data());
        while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
        gl.DeleteShader(s);
        throw ShaderError(type == GL_VERTEX_SHADER ? "vertex" : "fragment", src.file, log);
    }
    return s;
}

}  // namespace

ShaderProgram::ShaderProgram(const GlApi& gl, const ShaderSource& vs, const ShaderSource& fs, bool checking)
    : gl_(gl), name_(vs.file + " + " + fs.file), checking_(checking) {
    GLuint v = compile(gl, GL_VERTEX_SHADER, vs);
    GLuint f = 0;
    try {
        f = compile(gl, GL_FRAGMENT_SHADER, fs);
    } catch (...) {
        gl.DeleteShader(v);
        throw;
    }
    id_ = gl.CreateProgram();
    gl.AttachShader(id_, v);
    gl.AttachShader(id_, f);
    gl.LinkProgram(id_);
    gl.DetachShader(id_, v);
    gl.DetachShader(id_, f);
    gl.DeleteShader(v);
    gl.DeleteShader(f);
    GLint ok = 0, len = 0;
    gl.GetProgramiv(id_, GL_LINK_STATUS, &ok);
    if (!ok) {
        gl.GetProgramiv(id_, GL_INFO_LOG_LENGTH, &len);
        std::string log(static_cast<std::size_t>(std::max(len, 1)), '\0');
        gl.GetProgramInfoLog(id_, len, nullptr, log.data());
        while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
        gl.DeleteProgram(id_);
        id_ = 0;
        throw ShaderError("link", name_, log);
    }
    GLint count = 0;
    gl.GetProgramiv(id_, GL_ACTIVE_UNIFORMS, &count);
    for (GLint i = 0; i < count; ++i) {
        char buf[256];
        GLsizei n = 0;
        GLint size = 0;
        GLenum type = 0;
        gl.GetActiveUniform(id_, static_cast<GLuint>(i), sizeof buf, &n, &size, &type, buf);
        std::string uname(buf, static_cast<std::size_t>(n));
        if (uname.size() > 3 && uname.compare(uname.size() - 3, 3, "[0]") == 0) uname.resize(uname.size() - 3);
        uniforms_[uname] = {gl.GetUniformLocation(id_, uname.c_str()), type, false};
    }
}

ShaderProgram::~ShaderProgram() {
    if (id_) gl_.DeleteProgram(id_);
}

void ShaderProgram::use() const { gl_.UseProgram(id_); }

std::map<std::string, GLenum> ShaderProgram::active_uniforms() const {
    std::map<std::string, GLenum> m;
    for (auto& [k, u] : uniforms_) m[k] = u.type;
    return m;
}

ShaderProgram::Uniform* ShaderProgram::find(const char* name, GLenum type) {
    auto it = uniforms_.find(std::string_view(name));
    if (it == uniforms_.end()) {
        if (checking_) problems_.push_back(name_ + ": " + name + " is not an active uniform");
        return nullptr;
    }
    bool type_ok = it->second.type == type || (type == GL_INT && it->second.type == GL_SAMPLER_2D) ||
                   (type == GL_INT && it->second.type == GL_BOOL);
    if (checking_ && !type_ok) problems_.push_back(name_ + ": " + name + " is set with the wrong type");
    it->second.set = true;
    return &it->second;
}

void ShaderProgram::set(const char* n, int v) {
    if (auto* u = find(n, GL_INT)) gl_.Uniform1i(u->location, v);
}
void ShaderProgram::set(const char* n, float v) {
    if (auto* u = find(n, GL_FLOAT)) gl_.Uniform1f(u->location, v);
}
void ShaderProgram::set(const char* n, float x, float y) {
    if (auto* u = find(n, GL_FLOAT_VEC2)) gl_.Uniform2f(u->location, x, y);
}
void ShaderProgram::set(const char* n, float x, float y, float z) {
    if (auto* u = find(n, GL_FLOAT_VEC3)) gl_.Uniform3f(u->location, x, y, z);
}
void ShaderProgram::set(const char* n, float x, float y, float z, float w) {
    if (auto* u = find(n, GL_FLOAT_VEC4)) gl_.Uniform4f(u->location, x, y, z, w);
}
void ShaderProgram::set_matrix(const char* n, const float* m) {
    if (auto* u = find(n, GL_FLOAT_MAT4)) gl_.UniformMatrix4fv(u->location, 1, GL_FALSE, m);
}

void ShaderProgram::check_ready() {
    if (!checking_) return;
    for (auto& [k, u] : uniforms_)
        if (!u.set) {
            std::string p = name_ + ": active uniform " + k + " was never set";
            bool seen = false;
            for (auto& q : problems_) seen |= q == p;
            if (!seen) problems_.push_back(p);
        }
}

}  // namespace rosemotion::render
