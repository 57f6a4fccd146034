#pragma once
// GLSL sources of the Kinect renderer and a helper that builds a GL program.
// GLSL 3.30 core, so the same sources run on 3.3 and 4.5 contexts.
//
// Vertex attributes (locations): 0 position in mesh frame M (metres), 1 normal in
// M, 2 texture coordinate, 3 linear RGB colour in [0, 1].
// Fragment outputs: 0 colour (stored B, G, R, 1 so read-back is OpenCV order),
// 1 label (unsigned integer), 2 depth along the optical z axis (metres).

namespace singulate::sim {

extern const char* const kSceneVertexShader;
extern const char* const kSceneFragmentShader;

/// Compiles and links a program from vertex and fragment sources; the current
/// context must be a GL 3.3+ core context. Returns the GL program name.
/// Throws RenderError with the compiler log on failure.
unsigned int buildShaderProgram(const char* vertex_source, const char* fragment_source);

}  // namespace singulate::sim
