// Clustered PCA (Sloan, Hall, Hart & Snyder, SIGGRAPH 2003) with bisecting k-means clusters and
// exact per-cluster eigenvectors (Eigen).
#include <penumbra/bake/cpca.h>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace penumbra::bake {
namespace {

using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Cluster {
  std::vector<std::uint32_t> members;  // ascending
  std::vector<double> mean;
  double sse = 0;
  bool splittable = true;
};

class Clusterer {
 public:
  Clusterer(const float* data, std::size_t dimension) : x_(data), d_(dimension) {}

  void stats(Cluster& c) const {
    c.mean.assign(d_, 0.0);
    for (std::uint32_t p : c.members) {
      const float* row = x_ + std::size_t(p) * d_;
      for (std::size_t k = 0; k < d_; ++k) c.mean[k] += row[k];
    }
    for (double& m : c.mean) m /= double(c.members.size());
    c.sse = 0;
    for (std::uint32_t p : c.members) c.sse += distance2(p, c.mean);
  }

  double distance2(std::uint32_t p, const std::vector<double>& centre) const {
    const float* row = x_ + std::size_t(p) * d_;
    double s = 0;
    for (std::size_t k = 0; k < d_; ++k) {
      const double e = row[k] - centre[k];
      s += e * e;
    }
    return s;
  }

  // Splits c in two along its principal axis, refined by 2-means; false when it cannot be split
  // (all points equal, or 2-means leaves a side empty).
  bool split(const Cluster& c, Cluster* a, Cluster* b) const {
    if (c.members.size() < 2 || !(c.sse > 0)) return false;
    std::uint32_t far = c.members[0];
    double farD = -1;
    for (std::uint32_t p : c.members) {
      const double dd = distance2(p, c.mean);
      if (dd > farD) {
        farD = dd;
        far = p;
      }
    }
    std::vector<double> v(d_), next(d_);
    for (std::size_t k = 0; k < d_; ++k) v[k] = x_[std::size_t(far) * d_ + k] - c.mean[k];
    for (int it = 0; it < 20; ++it) {  // power iteration on the cluster's scatter matrix
      std::fill(next.begin(), next.end(), 0.0);
      for (std::uint32_t p : c.members) {
        const float* row = x_ + std::size_t(p) * d_;
        double dot = 0;
        for (std::size_t k = 0; k < d_; ++k) dot += (row[k] - c.mean[k]) * v[k];
        for (std::size_t k = 0; k < d_; ++k) next[k] += dot * (row[k] - c.mean[k]);
      }
      double norm = 0;
      for (double e : next) norm += e * e;
      norm = std::sqrt(norm);
      if (!(norm > 0)) break;
      for (std::size_t k = 0; k < d_; ++k) v[k] = next[k] / norm;
    }
    std::vector<std::uint8_t> side(c.members.size());
    for (std::size_t i = 0; i < c.members.size(); ++i) {
      const float* row = x_ + std::size_t(c.members[i]) * d_;
      double dot = 0;
      for (std::size_t k = 0; k < d_; ++k) dot += (row[k] - c.mean[k]) * v[k];
      side[i] = dot < 0 ? 1 : 0;
    }
    for (int it = 0; it < 20; ++it) {
      a->members.clear();
      b->members.clear();
      for (std::size_t i = 0; i < c.members.size(); ++i)
        (side[i] ? b : a)->members.push_back(c.members[i]);
      if (a->members.empty() || b->members.empty()) return false;
      stats(*a);
      stats(*b);
      bool moved = false;
      for (std::size_t i = 0; i < c.members.size(); ++i) {
        const std::uint8_t s =
            distance2(c.members[i], b->mean) < distance2(c.members[i], a->mean) ? 1 : 0;
        moved = moved || s != side[i];
        side[i] = s;
      }
      if (!moved) return true;
    }
    a->members.clear();
    b->members.clear();
    for (std::size_t i = 0; i < c.members.size(); ++i)
      (side[i] ? b : a)->members.push_back(c.members[i]);
    if (a->members.empty() || b->members.empty()) return false;
    stats(*a);
    stats(*b);
    return true;
  }

 private:
  const float* x_;
  std::size_t d_;
};

// The N leading principal vectors of the centred rows (m × D), orthonormal, sign-fixed, as D-long
// rows; rows past the rank are zero.
Matrix principalVectors(const Matrix& centred, int n) {
  const Eigen::Index m = centred.rows(), d = centred.cols();
  Matrix out = Matrix::Zero(n, d);
  if (n == 0 || m == 0) return out;
  Eigen::VectorXd values;
  Matrix vectors;  // columns: unit vectors in R^D, by decreasing eigenvalue
  if (m <= d) {
    const Eigen::MatrixXd gram = centred * centred.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(gram);
    values = eig.eigenvalues().reverse();
    const Eigen::MatrixXd u = eig.eigenvectors().rowwise().reverse();
    vectors = centred.transpose() * u;  // columns scaled by √λ
    for (Eigen::Index k = 0; k < vectors.cols(); ++k) {
      const double norm = vectors.col(k).norm();
      if (norm > 0) vectors.col(k) /= norm;
    }
  } else {
    const Eigen::MatrixXd cov = centred.transpose() * centred;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
    values = eig.eigenvalues().reverse();
    vectors = eig.eigenvectors().rowwise().reverse();
  }
  const double top = values.size() > 0 ? std::max(values(0), 0.0) : 0.0;
  int kept = 0;
  for (int k = 0; k < vectors.cols() && kept < n; ++k) {
    // Variance below rounding of the largest (σ below 1e-7 of σ_max) is noise, and its direction
    // from the Gram path is not orthogonal to the others: stop there.
    if (!(values(k) > 1e-14 * top) || !(values(k) > 0)) break;
    Eigen::VectorXd b = vectors.col(k);
    // Modified Gram–Schmidt against the vectors kept, so the basis is orthonormal to rounding.
    for (int j = 0; j < kept; ++j) b -= out.row(j).transpose().dot(b) * out.row(j).transpose();
    const double norm = b.norm();
    if (!(norm > 0.5)) break;
    b /= norm;
    Eigen::Index arg = 0;
    b.cwiseAbs().maxCoeff(&arg);
    if (b(arg) < 0) b = -b;
    out.row(kept++) = b.transpose();
  }
  return out;
}

core::Expected<CpcaResult> run(const float* data, std::size_t points, std::size_t dim,
                               const CpcaSettings& s) {
  for (std::size_t p = 0; p < points; ++p)
    for (std::size_t k = 0; k < dim; ++k)
      if (!std::isfinite(data[p * dim + k]))
        return core::Status::invalid("CPCA input point " + std::to_string(p) + " value " +
                                     std::to_string(k) + " is not finite");
  const Clusterer clusterer(data, dim);
  std::vector<Cluster> clusters(1);
  clusters[0].members.resize(points);
  for (std::size_t p = 0; p < points; ++p) clusters[0].members[p] = std::uint32_t(p);
  clusterer.stats(clusters[0]);
  while (int(clusters.size()) < s.clusters) {
    std::size_t pick = clusters.size();
    for (std::size_t c = 0; c < clusters.size(); ++c)
      if (clusters[c].splittable &&
          (pick == clusters.size() || clusters[c].sse > clusters[pick].sse))
        pick = c;
    if (pick == clusters.size()) break;
    Cluster a, b;
    if (!clusterer.split(clusters[pick], &a, &b)) {
      clusters[pick].splittable = false;
      continue;
    }
    clusters[pick] = std::move(a);
    clusters.push_back(std::move(b));
  }

  CpcaResult r;
  r.points = points;
  r.dimension = dim;
  r.clusters = int(clusters.size());
  r.vectors = s.vectors;
  r.weightStorage = s.weights;
  const std::size_t n = std::size_t(s.vectors), rows = n + 1;
  r.clusterOf.assign(points, 0);
  r.basis.assign(clusters.size() * rows * dim, 0.0f);
  r.weights.assign(points * n, 0.0f);
  r.clusterSize.resize(clusters.size());
  if (s.weights == CpcaWeights::kInt16) {
    r.qweights.assign(points * n, 0);
    r.weightScale.assign(clusters.size() * n, 0.0f);
  }
  tbb::parallel_for(std::size_t(0), clusters.size(), [&](std::size_t c) {
    const Cluster& cl = clusters[c];
    float* mean = r.basis.data() + c * rows * dim;
    for (std::size_t k = 0; k < dim; ++k) mean[k] = float(cl.mean[k]);
    Matrix centred(Eigen::Index(cl.members.size()), Eigen::Index(dim));
    for (std::size_t i = 0; i < cl.members.size(); ++i)
      for (std::size_t k = 0; k < dim; ++k)
        centred(Eigen::Index(i), Eigen::Index(k)) =
            double(data[std::size_t(cl.members[i]) * dim + k]) - double(mean[k]);
    const Matrix b = principalVectors(centred, s.vectors);
    for (std::size_t v = 0; v < n; ++v)
      for (std::size_t k = 0; k < dim; ++k)
        mean[(v + 1) * dim + k] = float(b(Eigen::Index(v), Eigen::Index(k)));
    // Weights against the stored (float) vectors, so reconstruction uses what the pack holds.
    std::vector<double> w(cl.members.size() * n, 0.0);
    for (std::size_t i = 0; i < cl.members.size(); ++i)
      for (std::size_t v = 0; v < n; ++v) {
        const float* bv = mean + (v + 1) * dim;
        double dot = 0;
        for (std::size_t k = 0; k < dim; ++k)
          dot += double(bv[k]) * centred(Eigen::Index(i), Eigen::Index(k));
        w[i * n + v] = dot;
      }
    for (std::size_t v = 0; v < n; ++v) {
      double scale = 0;
      if (s.weights == CpcaWeights::kInt16) {
        double big = 0;
        for (std::size_t i = 0; i < cl.members.size(); ++i)
          big = std::max(big, std::fabs(w[i * n + v]));
        scale = float(big / 32767.0);
        r.weightScale[c * n + v] = float(scale);
        scale = r.weightScale[c * n + v];
      }
      for (std::size_t i = 0; i < cl.members.size(); ++i) {
        const std::size_t p = cl.members[i];
        if (s.weights == CpcaWeights::kFloat32) {
          r.weights[p * n + v] = float(w[i * n + v]);
        } else {
          const long q = scale > 0 ? std::lround(w[i * n + v] / scale) : 0;
          const auto qs = std::int16_t(std::clamp<long>(q, -32767, 32767));
          r.qweights[p * n + v] = qs;
          r.weights[p * n + v] = float(double(qs) * scale);
        }
      }
    }
    for (std::uint32_t p : cl.members) r.clusterOf[p] = std::uint32_t(c);
    r.clusterSize[c] = std::uint32_t(cl.members.size());
  });

  double err = 0, total = 0, maxErr = 0, maxNorm = 0;
  std::vector<float> xhat(dim);
  for (std::size_t p = 0; p < points; ++p) {
    reconstructCpcaPoint(r, p, xhat.data());
    double e = 0, t = 0;
    for (std::size_t k = 0; k < dim; ++k) {
      const double x = data[p * dim + k];
      e += (x - xhat[k]) * (x - xhat[k]);
      t += x * x;
    }
    err += e;
    total += t;
    maxErr = std::max(maxErr, std::sqrt(e));
    maxNorm = std::max(maxNorm, std::sqrt(t));
  }
  r.relativeError = total > 0 ? std::sqrt(err / total) : 0.0;
  r.maxPointError = maxNorm > 0 ? maxErr / maxNorm : 0.0;
  return r;
}

}  // namespace

void reconstructCpcaPoint(const CpcaResult& r, std::size_t p, float* out) {
  const std::size_t dim = r.dimension, n = std::size_t(r.vectors);
  const float* rows = r.basis.data() + std::size_t(r.clusterOf[p]) * (n + 1) * dim;
  for (std::size_t k = 0; k < dim; ++k) {
    double x = rows[k];
    for (std::size_t v = 0; v < n; ++v) x += double(r.weights[p * n + v]) * rows[(v + 1) * dim + k];
    out[k] = float(x);
  }
}

core::Expected<CpcaResult> compressCpca(const float* data, std::size_t points,
                                        std::size_t dimension, const CpcaSettings& s) {
  if (s.clusters < 1 || s.clusters > kMaxCpcaClusters)
    return core::Status::usage("CPCA clusters " + std::to_string(s.clusters) +
                               " is out of range 1.." + std::to_string(kMaxCpcaClusters));
  if (s.vectors < 0 || s.vectors > kMaxCpcaVectors)
    return core::Status::usage("CPCA vectors " + std::to_string(s.vectors) +
                               " is out of range 0.." + std::to_string(kMaxCpcaVectors));
  if (s.threads < 0) return core::Status::usage("CPCA threads must be >= 0");
  if (points == 0 || dimension == 0)
    return core::Status::usage("CPCA needs at least one point of at least one value");
  if (points > std::numeric_limits<std::uint32_t>::max())
    return core::Status::usage("CPCA takes fewer than 2^32 points");
  try {
    if (s.threads > 0) {
      tbb::task_arena arena(s.threads);
      core::Expected<CpcaResult> out = core::Status::internal("CPCA did not run");
      arena.execute([&] { out = run(data, points, dimension, s); });
      return out;
    }
    return run(data, points, dimension, s);
  } catch (const std::bad_alloc&) {
    return core::Status::internal("CPCA ran out of memory");
  }
}

}  // namespace penumbra::bake
