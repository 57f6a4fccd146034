#include "sim/render/osmesa_context.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <array>

namespace singulate::sim {

struct OsMesaContext::Impl {
  OSMesaContext context = nullptr;
  // OSMesaMakeCurrent needs a colour buffer; all real drawing goes to FBOs.
  std::array<unsigned char, 4> dummy_buffer{};
};

namespace {

OSMesaContext createCoreContext(int major, int minor) {
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            0,  // depth lives in the renderer's FBO
                            OSMESA_STENCIL_BITS,
                            0,
                            OSMESA_ACCUM_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            major,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            minor,
                            0};
  return OSMesaCreateContextAttribs(attributes, nullptr);
}

std::string glString(GLenum name) {
  const auto* s = reinterpret_cast<const char*>(glGetString(name));
  return s ? std::string(s) : std::string("<unknown>");
}

}  // namespace

OsMesaContext::OsMesaContext() : impl_(std::make_unique<Impl>()) {
  impl_->context = createCoreContext(4, 5);
  if (!impl_->context) impl_->context = createCoreContext(3, 3);
  if (!impl_->context) {
    throw RenderError("OSMesa: cannot create an OpenGL 4.5 or 3.3 core-profile context (is libosmesa6 installed?)");
  }
  makeCurrent();
  version_ = glString(GL_VERSION);
}

OsMesaContext::~OsMesaContext() {
  if (impl_ && impl_->context) {
    if (isCurrent()) OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    OSMesaDestroyContext(impl_->context);
  }
}

bool OsMesaContext::isCurrent() const { return OSMesaGetCurrentContext() == impl_->context; }

void OsMesaContext::makeCurrent() {
  if (isCurrent()) return;
  if (!OSMesaMakeCurrent(impl_->context, impl_->dummy_buffer.data(), GL_UNSIGNED_BYTE, 1, 1)) {
    throw RenderError("OSMesa: OSMesaMakeCurrent failed");
  }
}

}  // namespace singulate::sim
