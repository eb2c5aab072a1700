#include "sim/render/gl_context.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "sim/render/gl.hpp"

namespace rlnav {
namespace {

TEST(GlContext, OsMesaGivesA33CoreContext) {
  auto ctx = make_osmesa_context(64, 32);
  ctx->make_current();
  GLint major = 0, minor = 0, profile = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
  EXPECT_GE(major * 10 + minor, 33);
  EXPECT_TRUE(profile & GL_CONTEXT_CORE_PROFILE_BIT);
  EXPECT_NE(ctx->description().find("OpenGL"), std::string::npos);
}

TEST(GlContext, ReadsRowsTopToBottom) {
  auto ctx = make_osmesa_context(64, 32);
  ctx->make_current();
  glClearColor(0, 0, 1, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  // GL's window origin is the bottom left: this scissor is the image's top half.
  glEnable(GL_SCISSOR_TEST);
  glScissor(0, 16, 64, 16);
  glClearColor(1, 0, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  Image img;
  ctx->read_rgb(img);
  ASSERT_EQ(img.width, 64);
  ASSERT_EQ(img.height, 32);
  EXPECT_EQ(img.at(10, 0)[0], 255);
  EXPECT_EQ(img.at(10, 15)[0], 255);
  EXPECT_EQ(img.at(10, 16)[2], 255);
  EXPECT_EQ(img.at(10, 16)[0], 0);
  EXPECT_EQ(img.at(63, 31)[2], 255);
}

TEST(GlContext, TwoContextsKeepTheirOwnPictures) {
  auto a = make_osmesa_context(8, 8), b = make_osmesa_context(8, 8);
  a->make_current();
  glClearColor(1, 0, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  b->make_current();
  glClearColor(0, 1, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  Image ia, ib;
  b->read_rgb(ib);
  a->make_current();
  a->read_rgb(ia);
  EXPECT_EQ(ia.at(3, 3)[0], 255);
  EXPECT_EQ(ib.at(3, 3)[1], 255);
}

TEST(GlContext, BadSizesAreInputErrors) {
  EXPECT_THROW(make_osmesa_context(0, 10), InputError);
  EXPECT_THROW(make_osmesa_context(10, 20000), InputError);
}

}  // namespace
}  // namespace rlnav
