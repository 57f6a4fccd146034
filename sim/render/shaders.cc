#include "sim/render/shaders.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <string>

#include "sim/render/osmesa_context.h"

namespace singulate::sim {

const char* const kSceneVertexShader = R"glsl(
#version 330 core
layout(location = 0) in vec3 a_p_M;
layout(location = 1) in vec3 a_n_M;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec3 a_rgb;

uniform mat4 u_clip_from_M;  // projection * X_CB * X_BM
uniform vec4 u_z_row_CM;     // third row of X_CM: optical z of a point of M
uniform mat3 u_R_BM;         // orientation of M in base frame B, for normals

out vec3 v_n_B;
out vec2 v_uv;
out vec3 v_rgb;
out float v_z_C;

void main() {
  vec4 p_M = vec4(a_p_M, 1.0);
  v_n_B = u_R_BM * a_n_M;
  v_uv = a_uv;
  v_rgb = a_rgb;
  // Optical z is affine on a triangle, so perspective-correct interpolation of it is exact.
  v_z_C = dot(u_z_row_CM, p_M);
  gl_Position = u_clip_from_M * p_M;
}
)glsl";

const char* const kSceneFragmentShader = R"glsl(
#version 330 core
in vec3 v_n_B;
in vec2 v_uv;
in vec3 v_rgb;
in float v_z_C;

uniform sampler2D u_texture;
uniform bool u_has_texture;
uniform uint u_label;
uniform vec3 u_light_B;  // unit vector towards the light, base frame
uniform float u_ambient;
uniform float u_diffuse;

layout(location = 0) out vec4 out_bgra;
layout(location = 1) out uint out_label;
layout(location = 2) out float out_z_C;

void main() {
  vec3 albedo = v_rgb;
  if (u_has_texture) albedo *= texture(u_texture, v_uv).rgb;
  vec3 n_B = normalize(v_n_B);
  if (!gl_FrontFacing) n_B = -n_B;  // two-sided lighting when culling is off
  float lambert = max(dot(n_B, u_light_B), 0.0);
  vec3 rgb = clamp(albedo * (u_ambient + u_diffuse * lambert), 0.0, 1.0);
  out_bgra = vec4(rgb.b, rgb.g, rgb.r, 1.0);
  out_label = u_label;
  out_z_C = v_z_C;
}
)glsl";

namespace {

GLuint compileShader(GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<std::size_t>(length > 0 ? length : 1), '\0');
    glGetShaderInfoLog(shader, length, nullptr, log.data());
    glDeleteShader(shader);
    throw RenderError(std::string(type == GL_VERTEX_SHADER ? "vertex" : "fragment") +
                      " shader does not compile: " + log);
  }
  return shader;
}

}  // namespace

unsigned int buildShaderProgram(const char* vertex_source, const char* fragment_source) {
  const GLuint vs = compileShader(GL_VERTEX_SHADER, vertex_source);
  GLuint fs = 0;
  try {
    fs = compileShader(GL_FRAGMENT_SHADER, fragment_source);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);  // flagged; freed with the program
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<std::size_t>(length > 0 ? length : 1), '\0');
    glGetProgramInfoLog(program, length, nullptr, log.data());
    glDeleteProgram(program);
    throw RenderError("shader program does not link: " + log);
  }
  return program;
}

}  // namespace singulate::sim
