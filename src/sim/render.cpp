// Off-screen rendering: an OSMesa (software OpenGL) context, MuJoCo's renderer drawing into its
// off-screen framebuffer, and libpng encoding the pixels read back.
//
// libOSMesa is loaded when the first Renderer is made (dlopen), not linked: it pulls in Mesa's
// LLVM (about 130 MB of libraries), whose loading and relocation cost every seqsync process some
// 35 ms at start (measured: `seqsync learn` of 20 demonstrations spends less than that learning).
// It is opened RTLD_GLOBAL, so MuJoCo's own GL loader finds its functions as when it was linked.
#include "seqsync/sim/render.hpp"

#include <GL/osmesa.h>
#include <dlfcn.h>
#include <mujoco/mujoco.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "seqsync/data/error.hpp"

namespace seqsync::sim {

namespace {
constexpr int kMaxSize = 4096;   // pixels per side: far beyond any report picture, and bounds the memory
constexpr int kMaxGeoms = 1000;  // visual scene capacity: geoms, sites and decorations (the box scene has 30)

// The OSMesa and GL functions render.cpp calls, from libOSMesa opened at first use.
struct OsMesa {
  decltype(&::OSMesaCreateContextExt) create_context = nullptr;
  decltype(&::OSMesaMakeCurrent) make_current = nullptr;
  decltype(&::OSMesaDestroyContext) destroy_context = nullptr;
  decltype(&::glPixelStorei) pixel_store = nullptr;
  std::string error;  // why it could not be loaded, "" when it was
};

template <class F>
void find_symbol(void* library, const char* name, F& out, std::string& error) {
  out = reinterpret_cast<F>(::dlsym(library, name));
  if (out == nullptr && error.empty()) error = std::string("libOSMesa has no ") + name;
}

const OsMesa& osmesa() {
  static const OsMesa loaded = [] {
    OsMesa m;
    void* library = nullptr;
    // The soname of Debian's Mesa, then the development link (another Mesa build).
    for (const char* name : {"libOSMesa.so.8", "libOSMesa.so"})
      if ((library = ::dlopen(name, RTLD_NOW | RTLD_GLOBAL)) != nullptr) break;
    if (library == nullptr) {
      const char* why = ::dlerror();
      m.error = std::string("cannot load libOSMesa (software OpenGL, Debian package libosmesa6): ") +
                (why != nullptr ? why : "not found");
      return m;
    }
    find_symbol(library, "OSMesaCreateContextExt", m.create_context, m.error);
    find_symbol(library, "OSMesaMakeCurrent", m.make_current, m.error);
    find_symbol(library, "OSMesaDestroyContext", m.destroy_context, m.error);
    find_symbol(library, "glPixelStorei", m.pixel_store, m.error);
    return m;  // never closed: MuJoCo keeps pointers to its GL functions
  }();
  return loaded;
}
}  // namespace

std::string check(const RenderConfig& config) {
  if (config.width < 1 || config.width > kMaxSize || config.height < 1 || config.height > kMaxSize)
    return "render size must be in [1, " + std::to_string(kMaxSize) + "] pixels per side";
  if (!std::isfinite(config.azimuth)) return "camera azimuth must be finite";
  if (!(config.elevation >= -90.0 && config.elevation <= 90.0)) return "camera elevation must be in [-90, 90] degrees";
  if (!(config.distance >= 0.0 && config.distance < 1e6)) return "camera distance must be in [0, 1e6) m (0: automatic)";
  if (!config.lookat.allFinite() && !config.lookat.array().isNaN().all())
    return "camera lookat must be finite, or all NaN for the model's centre";
  return "";
}

std::vector<unsigned char> encode_png(const Image& image) {
  if (image.width < 1 || image.height < 1 ||
      image.rgb.size() != 3 * static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height))
    throw ConfigError("image of " + std::to_string(image.width) + " x " + std::to_string(image.height) +
                      " pixels has " + std::to_string(image.rgb.size()) + " bytes of RGB");
  // libpng's simplified API: no setjmp/longjmp through C++ frames. One pass into a buffer of the
  // worst-case size (stored blocks), shrunk afterwards.
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  std::vector<unsigned char> out(PNG_IMAGE_PNG_SIZE_MAX(png));
  png_alloc_size_t size = out.size();
  const int ok = png_image_write_to_memory(&png, out.data(), &size, 0, image.rgb.data(), 0, nullptr);
  const std::string message = png.message;
  png_image_free(&png);
  if (!ok) throw MachineError("PNG encoding failed: " + message);
  out.resize(size);
  return out;
}

struct Renderer::Impl {
  const mjModel* model = nullptr;
  OSMesaContext gl = nullptr;
  // OSMesa needs a default framebuffer to make the context current; MuJoCo draws into its own
  // off-screen framebuffer object, so this one stays tiny.
  unsigned char window[4 * 4 * 4] = {};
  mjvScene scene;
  mjrContext context;
  mjvOption option;
  mjvPerturb perturb;
  bool scene_made = false, context_made = false;
  int off_width = 0, off_height = 0;  // size of MuJoCo's off-screen framebuffer
  mjData* scratch = nullptr;          // a copy of the rendered state (mjv_updateScene writes to mjData)
  std::vector<unsigned char> pixels;  // as read back: rows from the bottom

  ~Impl() {
    if (gl) {
      make_current();  // deleting GL objects needs the context current
      if (context_made) mjr_freeContext(&context);
      osmesa().make_current(nullptr, nullptr, 0, 0, 0);
      osmesa().destroy_context(gl);
    }
    if (scene_made) mjv_freeScene(&scene);
    if (scratch) mj_deleteData(scratch);
  }

  bool make_current() { return osmesa().make_current(gl, window, GL_UNSIGNED_BYTE, 4, 4) == GL_TRUE; }

  // (Re)makes MuJoCo's rendering context with an off-screen framebuffer of at least width x height.
  // The framebuffer's size comes from the model (visual/global offwidth, offheight): MuJoCo 2.2
  // cannot resize it, so a larger picture gets a new context made from a shallow copy of the model
  // with larger sizes (mjr_makeContext only reads the model and keeps no pointer to it).
  void make_context(int width, int height) {
    if (context_made) {
      mjr_freeContext(&context);
      context_made = false;
    }
    mjModel sized = *model;
    sized.vis.global.offwidth = std::max(width, model->vis.global.offwidth);
    sized.vis.global.offheight = std::max(height, model->vis.global.offheight);
    mjr_defaultContext(&context);
    try {
      // install_mujoco_handlers() turns mju_error (no GL functions, incomplete framebuffer) into
      // std::runtime_error.
      mjr_makeContext(&sized, &context, mjFONTSCALE_150);
    } catch (const std::exception& e) {
      mjr_freeContext(&context);
      off_width = off_height = 0;  // the next render tries again
      throw MachineError(std::string("MuJoCo cannot render with the off-screen OpenGL context: ") + e.what());
    }
    context_made = true;
    off_width = context.offWidth;
    off_height = context.offHeight;
  }
};

Renderer::Renderer(const SceneModel& scene) : scene_(&scene), impl_(std::make_unique<Impl>()) {
  install_mujoco_handlers();
  Impl& r = *impl_;
  r.model = scene.mujoco_model();
  // RGBA, 24-bit depth and 8-bit stencil (MuJoCo's shadows and reflections use the stencil).
  if (!osmesa().error.empty()) throw MachineError(osmesa().error);
  r.gl = osmesa().create_context(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!r.gl) throw MachineError("cannot create an off-screen OpenGL context (OSMesaCreateContextExt failed)");
  if (!r.make_current()) throw MachineError("cannot make the off-screen OpenGL context current (OSMesa)");
  mjv_defaultScene(&r.scene);
  mjv_makeScene(r.model, &r.scene, kMaxGeoms);
  r.scene_made = true;
  mjv_defaultOption(&r.option);
  mjv_defaultPerturb(&r.perturb);
  const RenderConfig defaults;
  r.make_context(defaults.width, defaults.height);
  r.scratch = mj_makeData(r.model);
}

Renderer::~Renderer() = default;

Image Renderer::render(const Simulation& sim, const RenderConfig& config) {
  if (const std::string s = check(config); !s.empty()) throw ConfigError(s);
  if (&sim.scene() != scene_) throw ConfigError("the simulation's scene is not the one this renderer was made for");
  Impl& r = *impl_;
  if (!r.make_current()) throw MachineError("cannot make the off-screen OpenGL context current (OSMesa)");
  if (!r.context_made || config.width > r.off_width || config.height > r.off_height)
    r.make_context(config.width, config.height);

  // mjv_updateScene takes a mutable mjData (it uses its stack as scratch): render a copy, so the
  // Simulation stays untouched and const.
  mj_copyData(r.scratch, r.model, sim.mujoco_data());
  mjvCamera camera;
  mjv_defaultFreeCamera(r.model, &camera);  // lookat: model centre; distance: 1.5 x extent
  camera.azimuth = config.azimuth;
  camera.elevation = config.elevation;
  if (config.distance > 0.0) camera.distance = config.distance;
  if (config.lookat.allFinite())
    for (int i = 0; i < 3; ++i) camera.lookat[i] = config.lookat[i];
  mjv_updateScene(r.model, r.scratch, &r.option, &r.perturb, &camera, mjCAT_ALL, &r.scene);

  mjr_setBuffer(mjFB_OFFSCREEN, &r.context);
  const mjrRect viewport = {0, 0, config.width, config.height};
  mjr_render(viewport, &r.scene, &r.context);
  const std::size_t row = 3 * static_cast<std::size_t>(config.width);
  r.pixels.resize(row * static_cast<std::size_t>(config.height));
  osmesa().pixel_store(GL_PACK_ALIGNMENT, 1);  // rows of 3 * width bytes, unpadded, as `pixels` holds them
  mjr_readPixels(r.pixels.data(), nullptr, viewport, &r.context);
  if (const int error = mjr_getError(); error != 0)
    throw MachineError("OpenGL error " + std::to_string(error) + " while rendering");

  // OpenGL's rows start at the bottom; images' at the top.
  Image image;
  image.width = config.width;
  image.height = config.height;
  image.rgb.resize(r.pixels.size());
  for (int y = 0; y < config.height; ++y)
    std::memcpy(image.rgb.data() + static_cast<std::size_t>(y) * row,
                r.pixels.data() + static_cast<std::size_t>(config.height - 1 - y) * row, row);
  return image;
}

std::vector<unsigned char> Renderer::render_png(const Simulation& sim, const RenderConfig& config) {
  return encode_png(render(sim, config));
}

std::vector<unsigned char> render_png(const Simulation& sim, const RenderConfig& config) {
  if (const std::string s = check(config); !s.empty()) throw ConfigError(s);
  Renderer renderer(sim.scene());
  return renderer.render_png(sim, config);
}

}  // namespace seqsync::sim
