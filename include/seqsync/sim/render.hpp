// Off-screen pictures of a simulation (for reports: the scene at key moments of a run). Software
// OpenGL (OSMesa), so it needs no display or GPU. This header does not include MuJoCo or OSMesa.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "seqsync/sim/scene.hpp"
#include "seqsync/sim/simulation.hpp"

namespace seqsync::sim {

// The picture and its free camera (MuJoCo's orbiting camera: it looks at `lookat` from `distance`
// away, at `azimuth` degrees about the world z axis and `elevation` degrees above the horizontal;
// negative elevation looks down).
struct RenderConfig {
  int width = 480;  // pixels, 1..4096
  int height = 360;
  double azimuth = 135;    // deg
  double elevation = -25;  // deg, in [-90, 90]
  double distance = 0;     // m; 0: automatic, 1.5 x the model's extent (MuJoCo's default free camera)
  Eigen::Vector3d lookat = Eigen::Vector3d::Constant(NAN);  // world, m; all NaN: the model's centre
};

// Returns "" when valid, otherwise what is wrong.
std::string check(const RenderConfig& config);

// An RGB picture, rows from the top, 3 bytes per pixel: rgb.size() == 3 * width * height.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<unsigned char> rgb;
};

// Encodes an image as a PNG file (8-bit RGB, no interlacing); returns the file's bytes.
// Throws ConfigError when the image's size does not match its pixels, MachineError when libpng fails.
std::vector<unsigned char> encode_png(const Image& image);

// A reusable off-screen rendering context for one scene: the OSMesa context and MuJoCo's rendering
// context (its copies of the model's meshes, textures and fonts, made once) plus a scratch copy of
// the simulation state, so rendering never touches the Simulation. Several frames in a row cost
// only the rendering itself (see docs/simulation.md for the times).
//
// Not thread-safe, and MuJoCo's OpenGL function table is process-wide: use all Renderers of a
// process from one thread at a time. Each render makes the Renderer's context current in the
// calling thread, so several Renderers may take turns in one thread.
class Renderer {
 public:
  // `scene` must outlive the Renderer. Throws MachineError when no off-screen OpenGL
  // context can be created (or MuJoCo cannot use it).
  explicit Renderer(const SceneModel& scene);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  const SceneModel& scene() const { return *scene_; }

  // The current state of `sim` (a simulation of this Renderer's scene) as seen by the config's
  // camera. Throws ConfigError when the config is invalid or the simulation is of
  // another scene, MachineError when OpenGL fails.
  Image render(const Simulation& sim, const RenderConfig& config = {});
  // render(), encoded as a PNG file.
  std::vector<unsigned char> render_png(const Simulation& sim, const RenderConfig& config = {});

 private:
  struct Impl;
  const SceneModel* scene_;
  std::unique_ptr<Impl> impl_;
};

// Renders the current state of `sim` off-screen and returns a PNG file's bytes: a one-off
// Renderer for the simulation's scene (its setup costs more than a frame; use a Renderer for
// several pictures). Throws MachineError when no off-screen GL context can be created
// or the config is invalid.
std::vector<unsigned char> render_png(const Simulation& sim, const RenderConfig& config = {});

}  // namespace seqsync::sim
