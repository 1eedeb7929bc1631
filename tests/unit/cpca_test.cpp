// Clustered PCA (bake/cpca/cpca.h) on baked glossy matrices: full rank reproduces the input to
// float precision, one cluster's error equals the tail of the singular values of an independent
// SVD (Eigen's JacobiSVD), the error never increases with more vectors or more clusters, int16
// weights stay within half a step, identical bytes at any thread count, bad input refused.
#include <penumbra/bake/cpca.h>
#include <penumbra/bake/glossy_bake.h>

#include "test_meshes.h"

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

namespace penumbra::bake {
namespace {

// Shadowed order-3 matrices (81 values) of a sphere above a ground plane: real transfer with
// smooth variation and shadows.
const std::vector<float>& bakedMatrices(std::size_t* points) {
  static std::vector<float> data;
  static std::size_t count = 0;
  if (data.empty()) {
    MeshObject ball = test::icosphere(2, 0.5f, false, "ball");
    for (glm::vec3& p : ball.positions) p.z += 0.7f;
    MeshObject ground = test::plane(12, 2.0f, 0.0f, 1.0f, "ground");
    GlossySettings s;
    s.order = 3;
    s.rays = 256;
    auto r = bakeGlossy({ball, ground}, s);
    EXPECT_TRUE(r) << r.status().message();
    for (const GlossyObjectTransfer& o : r->objects)
      data.insert(data.end(), o.matrices.begin(), o.matrices.end());
    count = data.size() / 81;
  }
  *points = count;
  return data;
}

TEST(Cpca, FullRankReproducesTheInput) {
  std::size_t n = 0;
  const std::vector<float>& x = bakedMatrices(&n);
  CpcaSettings s;
  s.clusters = 16;
  s.vectors = 64;  // below 81, but every cluster's centred rank is at most its size − 1
  s.weights = CpcaWeights::kFloat32;
  // Few points per cluster: rank below 64 everywhere, so the fit is exact. The bake gives 331
  // points (the ball's 162 vertices and the ground's 169); all of them are used.
  ASSERT_GE(n, 300u);
  const std::size_t m = n;
  std::vector<float> small(x.begin(), x.begin() + std::ptrdiff_t(m * 81));
  auto r = compressCpca(small.data(), m, 81, s);
  ASSERT_TRUE(r) << r.status().message();
  // The claim needs N >= every cluster's centred rank: checked by an SVD of each cluster.
  for (int c = 0; c < r->clusters; ++c) {
    std::vector<std::size_t> members;
    for (std::size_t p = 0; p < m; ++p)
      if (r->clusterOf[p] == std::uint32_t(c)) members.push_back(p);
    Eigen::MatrixXd m(Eigen::Index(members.size()), 81);
    for (std::size_t i = 0; i < members.size(); ++i)
      for (int k = 0; k < 81; ++k) m(Eigen::Index(i), k) = small[members[i] * 81 + std::size_t(k)];
    const Eigen::MatrixXd centred = m.rowwise() - m.colwise().mean();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred);
    svd.setThreshold(1e-6);
    ASSERT_LE(svd.rank(), 64) << "cluster " << c;
  }
  EXPECT_LT(r->relativeError, 2e-6);
  std::vector<float> back(81);
  double worst = 0;
  for (std::size_t p = 0; p < m; ++p) {
    reconstructCpcaPoint(*r, p, back.data());
    for (int k = 0; k < 81; ++k)
      worst = std::max(worst, double(std::fabs(back[k] - small[p * 81 + k])));
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(Cpca, OneClusterErrorIsTheSvdTail) {
  std::size_t n = 0;
  const std::vector<float>& x = bakedMatrices(&n);
  Eigen::MatrixXd m(Eigen::Index(n), 81);
  for (std::size_t p = 0; p < n; ++p)
    for (int k = 0; k < 81; ++k) m(Eigen::Index(p), k) = x[p * 81 + k];
  const double total = m.squaredNorm();
  const Eigen::MatrixXd centred = m.rowwise() - m.colwise().mean();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred);
  const Eigen::VectorXd sigma = svd.singularValues();
  for (int vectors : {0, 1, 4, 12}) {
    CpcaSettings s;
    s.clusters = 1;
    s.vectors = vectors;
    s.weights = CpcaWeights::kFloat32;
    auto r = compressCpca(x.data(), n, 81, s);
    ASSERT_TRUE(r);
    double tail = 0;
    for (Eigen::Index k = vectors; k < sigma.size(); ++k) tail += sigma(k) * sigma(k);
    EXPECT_NEAR(r->relativeError, std::sqrt(tail / total), 1e-5) << vectors << " vectors";
  }
}

TEST(Cpca, ErrorNeverIncreasesWithVectorsOrClusters) {
  std::size_t n = 0;
  const std::vector<float>& x = bakedMatrices(&n);
  CpcaSettings s;
  s.weights = CpcaWeights::kFloat32;
  s.clusters = 8;
  double previous = std::numeric_limits<double>::infinity();
  for (int vectors = 0; vectors <= 12; ++vectors) {
    s.vectors = vectors;
    auto r = compressCpca(x.data(), n, 81, s);
    ASSERT_TRUE(r);
    EXPECT_LE(r->relativeError, previous * (1 + 1e-6)) << vectors << " vectors";
    previous = r->relativeError;
  }
  EXPECT_LT(previous, 0.5 * std::sqrt(1.0));
  s.vectors = 2;
  previous = std::numeric_limits<double>::infinity();
  double first = 0;
  for (int clusters : {1, 2, 3, 4, 8, 16, 32, 64}) {
    s.clusters = clusters;
    auto r = compressCpca(x.data(), n, 81, s);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->clusters, clusters);
    EXPECT_LE(r->relativeError, previous * (1 + 1e-6)) << clusters << " clusters";
    if (clusters == 1) first = r->relativeError;
    previous = r->relativeError;
  }
  EXPECT_LT(previous, 0.5 * first);  // clustering pays
}

TEST(Cpca, Int16WeightsStayWithinHalfAStep) {
  std::size_t n = 0;
  const std::vector<float>& x = bakedMatrices(&n);
  CpcaSettings s;
  s.clusters = 16;
  s.vectors = 6;
  s.weights = CpcaWeights::kFloat32;
  auto exact = compressCpca(x.data(), n, 81, s);
  s.weights = CpcaWeights::kInt16;
  auto q = compressCpca(x.data(), n, 81, s);
  ASSERT_TRUE(exact && q);
  ASSERT_EQ(exact->clusterOf, q->clusterOf);
  for (std::size_t p = 0; p < n; ++p)
    for (int k = 0; k < 6; ++k) {
      const float scale = q->weightScale[q->clusterOf[p] * 6 + std::size_t(k)];
      EXPECT_NEAR(q->weights[p * 6 + std::size_t(k)], exact->weights[p * 6 + std::size_t(k)],
                  0.5f * scale + 1e-7f);
      EXPECT_FLOAT_EQ(q->weights[p * 6 + std::size_t(k)],
                      float(q->qweights[p * 6 + std::size_t(k)]) * scale);
    }
  EXPECT_LT(q->relativeError, exact->relativeError + 1e-4);
}

TEST(Cpca, ByteIdenticalAtAnyThreadCount) {
  std::size_t n = 0;
  const std::vector<float>& x = bakedMatrices(&n);
  CpcaSettings s;
  s.clusters = 24;
  s.vectors = 5;
  std::vector<CpcaResult> runs;
  for (int threads : {1, 2, 8}) {
    s.threads = threads;
    auto r = compressCpca(x.data(), n, 81, s);
    ASSERT_TRUE(r);
    runs.push_back(std::move(*r));
  }
  for (std::size_t k = 1; k < runs.size(); ++k) {
    EXPECT_EQ(runs[k].clusterOf, runs[0].clusterOf);
    EXPECT_EQ(std::memcmp(runs[k].basis.data(), runs[0].basis.data(), runs[0].basis.size() * 4), 0);
    EXPECT_EQ(runs[k].qweights, runs[0].qweights);
  }
}

TEST(Cpca, BadInputIsRefused) {
  std::vector<float> x(10 * 4, 1.0f);
  CpcaSettings s;
  s.clusters = 0;
  EXPECT_EQ(compressCpca(x.data(), 10, 4, s).status().errorClass(), core::ErrorClass::kUsage);
  s.clusters = 2;
  s.vectors = 65;
  EXPECT_EQ(compressCpca(x.data(), 10, 4, s).status().errorClass(), core::ErrorClass::kUsage);
  s.vectors = 2;
  EXPECT_EQ(compressCpca(x.data(), 0, 4, s).status().errorClass(), core::ErrorClass::kUsage);
  x[13] = std::numeric_limits<float>::quiet_NaN();
  auto r = compressCpca(x.data(), 10, 4, s);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().errorClass(), core::ErrorClass::kInvalidInput);
  EXPECT_NE(r.status().message().find("point 3"), std::string::npos);
  // Identical points cannot be split: one cluster, zero error.
  std::vector<float> same(10 * 4, 0.25f);
  auto one = compressCpca(same.data(), 10, 4, s);
  ASSERT_TRUE(one);
  EXPECT_EQ(one->clusters, 1);
  EXPECT_EQ(one->relativeError, 0.0);
}

}  // namespace
}  // namespace penumbra::bake
