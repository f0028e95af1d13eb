#include "seqsync/sim/render.hpp"

#include <gtest/gtest.h>
#include <png.h>

#include <cstdlib>
#include <cstring>
#include <set>

#include "seqsync/data/error.hpp"
#include "seqsync/sim/teacher.hpp"

namespace seqsync::sim {
namespace {

// Decodes a PNG file with libpng (independently of encode_png) to 8-bit RGB, rows from the top.
Image decode_png(const std::vector<unsigned char>& file) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  Image image;
  if (!png_image_begin_read_from_memory(&png, file.data(), file.size())) {
    ADD_FAILURE() << "libpng cannot read the PNG: " << png.message;
    return image;
  }
  png.format = PNG_FORMAT_RGB;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.rgb.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, image.rgb.data(), 0, nullptr)) {
    ADD_FAILURE() << "libpng cannot decode the PNG: " << png.message;
    image.rgb.clear();
  }
  png_image_free(&png);
  return image;
}

std::set<unsigned> distinct_colours(const Image& image) {
  std::set<unsigned> colours;
  for (std::size_t i = 0; i + 2 < image.rgb.size(); i += 3)
    colours.insert(unsigned{image.rgb[i]} << 16 | unsigned{image.rgb[i + 1]} << 8 | image.rgb[i + 2]);
  return colours;
}

// The fraction of pixels that differ by more than a rounding step in some channel.
double changed_fraction(const Image& a, const Image& b) {
  EXPECT_EQ(a.rgb.size(), b.rgb.size());
  long changed = 0;
  for (std::size_t i = 0; i + 2 < a.rgb.size() && i + 2 < b.rgb.size(); i += 3)
    for (int c = 0; c < 3; ++c)
      if (std::abs(int{a.rgb[i + c]} - int{b.rgb[i + c]}) > 2) {
        ++changed;
        break;
      }
  return static_cast<double>(changed) / static_cast<double>(a.rgb.size() / 3);
}

const unsigned char kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

// One scene and renderer for the whole suite: making them is most of the cost.
class RenderTest : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = load_scene("box");
    renderer_ = std::make_unique<Renderer>(*scene_);
  }
  static void TearDownTestSuite() {
    renderer_.reset();
    scene_.reset();
  }
  // Activates every flow's first scripted MP (Init) and runs `ticks` control ticks.
  static void run_init(Simulation& sim, int ticks) {
    const auto& arms = sim.scene().spec().arms;
    for (int f = 0; f < sim.num_flows(); ++f) ASSERT_EQ(sim.set_primitive(f, arms[f].mps[0]), SimStatus::ok);
    for (int i = 0; i < ticks; ++i) ASSERT_EQ(sim.control_tick(), SimStatus::ok) << sim.error();
  }
  static std::shared_ptr<const SceneModel> scene_;
  static std::unique_ptr<Renderer> renderer_;
};
std::shared_ptr<const SceneModel> RenderTest::scene_;
std::unique_ptr<Renderer> RenderTest::renderer_;

TEST_F(RenderTest, PngAtResetHasTheRequestedSizeAndShowsAScene) {
  Simulation sim(scene_);
  const std::vector<unsigned char> png = renderer_->render_png(sim);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(std::memcmp(png.data(), kPngSignature, 8), 0);
  const Image decoded = decode_png(png);
  EXPECT_EQ(decoded.width, 480);
  EXPECT_EQ(decoded.height, 360);
  // Floor, table, box, drawer, arms, shadows and shading: many colours, not a blank frame.
  EXPECT_GE(distinct_colours(decoded).size(), 50u);
}

TEST_F(RenderTest, PngDecodesToTheRenderedPixels) {
  Simulation sim(scene_);
  RenderConfig config;
  config.width = 161;  // rows of 483 bytes: not a multiple of OpenGL's default 4-byte row alignment
  config.height = 91;
  const Image image = renderer_->render(sim, config);
  ASSERT_EQ(image.rgb.size(), 3u * 161 * 91);
  const Image decoded = decode_png(encode_png(image));
  EXPECT_EQ(decoded.width, 161);
  EXPECT_EQ(decoded.height, 91);
  EXPECT_TRUE(decoded.rgb == image.rgb);  // lossless
}

TEST_F(RenderTest, SameStateGivesTheSameImageAndAnotherStateADifferentOne) {
  Simulation sim(scene_);
  const Image at_reset = decode_png(renderer_->render_png(sim));
  EXPECT_TRUE(decode_png(renderer_->render_png(sim)).rgb == at_reset.rgb);
  // The one-off function renders the same picture as a reused Renderer.
  EXPECT_TRUE(decode_png(render_png(sim)).rgb == at_reset.rgb);

  run_init(sim, 150);  // 1.5 s: both hands move to their Init goals by the box
  const Image moved = decode_png(renderer_->render_png(sim));
  ASSERT_EQ(moved.rgb.size(), at_reset.rgb.size());
  EXPECT_GT(changed_fraction(at_reset, moved), 0.005);  // the arms (and their shadows) moved

  // Rendering does not touch the simulation: it goes on as if it had not been rendered.
  Simulation twin(scene_);
  run_init(twin, 150);
  EXPECT_EQ(sim.features(), twin.features());
  sim.reset();
  EXPECT_TRUE(decode_png(renderer_->render_png(sim)).rgb == at_reset.rgb);
}

TEST_F(RenderTest, CameraLooksWhereItIsTold) {
  Simulation sim(scene_);
  const auto centre_pixel = [](const Image& image) {
    const std::size_t i = 3 * (static_cast<std::size_t>(image.height / 2) * image.width + image.width / 2);
    return Eigen::Vector3i(image.rgb[i], image.rgb[i + 1], image.rgb[i + 2]);
  };
  // Straight down onto the box from 0.6 m: the centre of the picture is the orange box (rgba 0.85
  // 0.6 0.2), much redder than blue; onto the bare floor far from the table (rgba 0.85 0.85 0.85):
  // grey.
  RenderConfig top;
  top.width = 120;
  top.height = 90;
  top.elevation = -90;
  top.distance = 0.6;
  top.lookat = sim.object_position(0);
  const Image box = renderer_->render(sim, top);
  const Eigen::Vector3i on_box = centre_pixel(box);
  EXPECT_GT(on_box[0] - on_box[2], 60) << on_box.transpose();
  RenderConfig floor = top;
  floor.lookat = Eigen::Vector3d(1.5, -1.5, 0.0);
  const Eigen::Vector3i on_floor = centre_pixel(renderer_->render(sim, floor));
  EXPECT_LT(std::abs(on_floor[0] - on_floor[2]), 15) << on_floor.transpose();
  EXPECT_GT(on_floor[0], 30) << on_floor.transpose();  // lit, not the black background

  RenderConfig turned = top;
  turned.azimuth += 90;  // the box is longer in y than in x: a quarter turn changes the picture
  EXPECT_GT(changed_fraction(box, renderer_->render(sim, turned)), 0.05);
}

TEST_F(RenderTest, PicturesLargerThanTheModelsOffscreenBufferWork) {
  // The model's offscreen buffer is 640 x 480; a larger picture gets a larger one.
  Simulation sim(scene_);
  RenderConfig big;
  big.width = 800;
  big.height = 500;
  const Image image = decode_png(renderer_->render_png(sim, big));
  EXPECT_EQ(image.width, 800);
  EXPECT_EQ(image.height, 500);
  EXPECT_GE(distinct_colours(image).size(), 50u);
  // Then smaller ones again, from the same (larger) buffer.
  RenderConfig small;
  small.width = 64;
  small.height = 48;
  EXPECT_EQ(decode_png(renderer_->render_png(sim, small)).width, 64);
}

TEST_F(RenderTest, InvalidConfigsAndScenesAreRejected) {
  EXPECT_EQ(check(RenderConfig{}), "");
  const auto invalid = [](auto change) {
    RenderConfig config;
    change(config);
    return !check(config).empty();
  };
  EXPECT_TRUE(invalid([](RenderConfig& c) { c.width = 0; }));
  EXPECT_TRUE(invalid([](RenderConfig& c) { c.height = 5000; }));
  EXPECT_TRUE(invalid([](RenderConfig& c) { c.azimuth = NAN; }));
  EXPECT_TRUE(invalid([](RenderConfig& c) { c.elevation = -91; }));
  EXPECT_TRUE(invalid([](RenderConfig& c) { c.distance = -1; }));
  EXPECT_TRUE(invalid([](RenderConfig& c) { c.lookat = Eigen::Vector3d(0, NAN, 0); }));
  EXPECT_FALSE(invalid([](RenderConfig& c) { c.lookat = Eigen::Vector3d(0, 0, 0.8); }));

  Simulation sim(scene_);
  RenderConfig bad;
  bad.width = -3;
  EXPECT_THROW(renderer_->render(sim, bad), ConfigError);
  EXPECT_THROW(render_png(sim, bad), ConfigError);

  Simulation other(load_scene("simple"));
  EXPECT_THROW(renderer_->render(other, {}), ConfigError);
}

TEST_F(RenderTest, SimpleSceneRenders) {
  Simulation sim(load_scene("simple"));
  const Image image = decode_png(render_png(sim));
  EXPECT_EQ(image.width, 480);
  EXPECT_GE(distinct_colours(image).size(), 50u);
}

TEST(EncodePngTest, RejectsPixelsThatDoNotMatchTheSize) {
  Image image;
  image.width = 2;
  image.height = 2;
  image.rgb.assign(11, 0);
  EXPECT_THROW(encode_png(image), ConfigError);
  image.rgb.assign(12, 0);
  image.rgb[3] = 255;  // one red pixel
  const Image decoded = decode_png(encode_png(image));
  EXPECT_TRUE(decoded.rgb == image.rgb);
  image.width = 0;
  image.rgb.clear();
  EXPECT_THROW(encode_png(image), ConfigError);
}

}  // namespace
}  // namespace seqsync::sim
