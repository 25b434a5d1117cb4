// Move-only owners of OpenGL objects (STYLE.md habit 9) and shader compilation that throws with the GL's
// log. Needs a current GL 3.3 core context; functions come from epoxy.
#pragma once

#include <epoxy/gl.h>

#include <string>
#include <utility>

namespace siv::viewer {

// One GL name with its delete function.
template <void (*Delete)(GLuint)>
class GlName {
 public:
  GlName() = default;
  explicit GlName(GLuint id) : id_(id) {}
  GlName(GlName&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
  GlName& operator=(GlName&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, 0);
    }
    return *this;
  }
  GlName(const GlName&) = delete;
  GlName& operator=(const GlName&) = delete;
  ~GlName() { reset(); }
  GLuint get() const { return id_; }
  explicit operator bool() const { return id_ != 0; }
  void reset() {
    if (id_) Delete(id_);
    id_ = 0;
  }

 private:
  GLuint id_ = 0;
};

void delete_texture(GLuint id);
void delete_buffer(GLuint id);
void delete_vertex_array(GLuint id);
void delete_framebuffer(GLuint id);
void delete_program(GLuint id);

using GlTexture = GlName<delete_texture>;
using GlBuffer = GlName<delete_buffer>;
using GlVertexArray = GlName<delete_vertex_array>;
using GlFramebuffer = GlName<delete_framebuffer>;
using GlProgram = GlName<delete_program>;

GlTexture make_texture();
GlBuffer make_buffer();
GlVertexArray make_vertex_array();
GlFramebuffer make_framebuffer();

// Compiles and links a vertex and a fragment shader; throws siv::Error with the compiler's log naming `name`.
GlProgram make_program(const std::string& name, const char* vertex_source, const char* fragment_source);

// Throws siv::Error naming `where` if glGetError reports anything.
void check_gl(const char* where);

}  // namespace siv::viewer
