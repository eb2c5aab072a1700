#include "agent/nn.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <sstream>

namespace rlnav::agent {

// Loss L = sum(C .* Y) for a fixed random C, so dL/dY = C.
static double loss(Mlp& net, const Mat& X, const Mat& C) { return (net.forward(X).cwiseProduct(C)).sum(); }

static void gradient_check(Activation hidden, Activation out) {
  Rng rng(11);
  Mlp net({5, 7, 6, 3}, hidden, out);
  net.init(rng, 0.5f);
  Mat X(5, 4), C(3, 4);
  for (Eigen::Index i = 0; i < X.size(); ++i) X(i) = static_cast<float>(rng.uniform(-1, 1));
  for (Eigen::Index i = 0; i < C.size(); ++i) C(i) = static_cast<float>(rng.uniform(-1, 1));
  net.forward(X);
  const Mat dX = net.backward(C, true, true);
  const Vec analytic = net.grads();
  // Central differences in double around float parameters; h chosen for float32 rounding.
  const float h = 1e-3f;
  int checked = 0;
  for (Eigen::Index p = 0; p < net.num_params(); ++p) {
    const float keep = net.params()[p];
    net.params()[p] = keep + h;
    const double lp = loss(net, X, C);
    net.params()[p] = keep - h;
    const double lm = loss(net, X, C);
    net.params()[p] = keep;
    const double fd = (lp - lm) / (2.0 * h);
    EXPECT_NEAR(analytic[p], fd, 2e-3 + 2e-2 * std::abs(fd)) << "param " << p;
    ++checked;
  }
  EXPECT_EQ(checked, net.num_params());
  for (Eigen::Index i = 0; i < X.size(); ++i) {
    Mat Xp = X, Xm = X;
    Xp(i) += h;
    Xm(i) -= h;
    const double fd = (loss(net, Xp, C) - loss(net, Xm, C)) / (2.0 * h);
    EXPECT_NEAR(dX(i), fd, 2e-3 + 2e-2 * std::abs(fd)) << "input " << i;
  }
}

TEST(Mlp, GradientsReluTanhMatchFiniteDifferences) { gradient_check(Activation::Relu, Activation::Tanh); }
TEST(Mlp, GradientsReluLinearMatchFiniteDifferences) { gradient_check(Activation::Relu, Activation::Linear); }
TEST(Mlp, GradientsTanhTanhMatchFiniteDifferences) { gradient_check(Activation::Tanh, Activation::Tanh); }

// The ReLU's backward keeps the gradient where the unit is on and writes +0 elsewhere, bit for
// bit what Eigen's select gives (the masked loop must not change a single training result). 13 x 5
// units: full 8-wide blocks and a tail.
TEST(Mlp, ReluBackwardIsEigensSelectBitForBit) {
  Rng rng(5);
  Mlp net({3, 13, 1}, Activation::Relu, Activation::Linear);
  net.init(rng, 0.5f);
  Mat X(3, 5), dY(1, 5);
  for (Eigen::Index i = 0; i < X.size(); ++i) X(i) = static_cast<float>(rng.uniform(-1, 1));
  for (Eigen::Index i = 0; i < dY.size(); ++i) dY(i) = static_cast<float>(rng.uniform(-1, 1));
  dY(2) = -0.0f;
  net.forward(X);
  net.backward(dY);
  Mat a(13, 5);
  a.noalias() = net.W(0) * X;
  a.colwise() += net.b(0);
  a = a.cwiseMax(0.0f);
  Mat d(13, 5);
  d.noalias() = net.W(1).transpose() * dY;
  d = (a.array() > 0.0f).select(d, 0.0f);
  Mat dW0(13, 3);
  dW0.noalias() = d * X.transpose();
  const Vec db0 = d.rowwise().sum();
  int on = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i) on += a(i) > 0;
  EXPECT_GT(on, 10);
  EXPECT_LT(on, 55);
  EXPECT_EQ(0, std::memcmp(net.dW(0).data(), dW0.data(), sizeof(float) * 39));
  EXPECT_EQ(0, std::memcmp(net.db(0).data(), db0.data(), sizeof(float) * 13));
}

TEST(Mlp, ForwardOneEqualsBatchColumn) {
  Rng rng(3);
  Mlp net({4, 8, 2}, Activation::Relu, Activation::Tanh);
  net.init(rng, 0.5f);
  Mat X = Mat::Random(4, 3);
  const Mat Y = net.forward(X);
  Vec y(2);
  net.forward_one(X.col(1), y);
  EXPECT_NEAR((Y.col(1) - y).norm(), 0.0f, 1e-6f);
}

TEST(Mlp, SaveLoadRoundTripIsBitExact) {
  Rng rng(5);
  Mlp a({3, 4, 2}, Activation::Relu, Activation::Tanh), b({3, 4, 2}, Activation::Relu, Activation::Tanh);
  a.init(rng);
  std::stringstream ss;
  a.save(ss);
  b.load(ss);
  EXPECT_EQ(std::memcmp(a.params().data(), b.params().data(), sizeof(float) * a.num_params()), 0);
  Mlp c({3, 5, 2}, Activation::Relu, Activation::Tanh);
  std::stringstream s2;
  a.save(s2);
  EXPECT_THROW(c.load(s2), std::runtime_error);
}

TEST(Mlp, SoftUpdate) {
  Rng rng(6);
  Mlp a({2, 2}, Activation::Linear, Activation::Linear), t({2, 2}, Activation::Linear, Activation::Linear);
  a.params().setConstant(1.0f);
  t.params().setConstant(0.0f);
  t.soft_update_from(a, 0.25f);
  EXPECT_FLOAT_EQ(t.params()[0], 0.25f);
  t.soft_update_from(a, 0.25f);
  EXPECT_FLOAT_EQ(t.params()[0], 0.4375f);
}

TEST(Adam, MatchesHandComputedSteps) {
  // One parameter, gradients 1 then -2, lr 0.1, betas 0.9 / 0.999, eps 1e-8.
  Adam opt(1, 0.1f);
  Vec p(1), g(1);
  p[0] = 1.0f;
  g[0] = 1.0f;
  opt.step(p, g);
  // m = 0.1, v = 0.001, m_hat = 1, v_hat = 1: step 0.1 * 1 / (1 + 1e-8).
  EXPECT_NEAR(p[0], 0.9f, 1e-6f);
  g[0] = -2.0f;
  opt.step(p, g);
  // m = 0.09 - 0.2 = -0.11, v = 0.000999 + 0.004 = 0.004999; m_hat = -0.11 / 0.19, v_hat = 0.004999 / 0.001999.
  const double mh = -0.11 / 0.19, vh = 0.004999 / 0.001999;
  EXPECT_NEAR(p[0], 0.9 - 0.1 * mh / (std::sqrt(vh) + 1e-8), 1e-6);
}

TEST(Adam, MinimisesAQuadratic) {
  Adam opt(3, 0.05f);
  Vec p = Vec::Constant(3, 2.0f), g(3);
  for (int i = 0; i < 2000; ++i) {
    g = 2.0f * (p - Vec::LinSpaced(3, -1.0f, 1.0f));
    opt.step(p, g);
  }
  EXPECT_NEAR((p - Vec::LinSpaced(3, -1.0f, 1.0f)).norm(), 0.0f, 1e-2f);
}

}  // namespace rlnav::agent
