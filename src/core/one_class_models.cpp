// The paper's five one-class classifiers (Sec. IV-A) and their factory; the protocol that
// tunes them (spatial split, brute-force search, parameter file) is in one_class.cpp.
#include "wifi_map_merge/core/one_class.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>
#include <random>
#include <stdexcept>

namespace wifi_map_merge
{
namespace
{
cv::Mat asCvMat(const FeatureMatrix& matrix)
{
  // OpenCV reads the row-major Eigen storage directly.
  return cv::Mat(static_cast<int>(matrix.rows()), static_cast<int>(matrix.cols()), CV_32F,
                 const_cast<float*>(matrix.data()));
}

std::vector<double> linspace(double low, double high, int count)
{
  std::vector<double> values;
  for (int i = 0; i < count; ++i)
    values.push_back(count == 1 ? low : low + (high - low) * i / (count - 1));
  return values;
}

std::vector<double> logspace(double low, double high, int count)
{
  std::vector<double> values = linspace(std::log(low), std::log(high), count);
  for (double& v : values) v = std::exp(v);
  return values;
}

double require(const ParameterSet& parameters, const std::string& classifier,
               const std::string& key, double low, double high)
{
  const auto it = parameters.find(key);
  if (it == parameters.end())
    throw std::invalid_argument(classifier + ": missing parameter '" + key + "'");
  if (!(it->second >= low && it->second <= high))
    throw std::invalid_argument(classifier + ": parameter '" + key +
                                "' = " + std::to_string(it->second) + " is outside [" +
                                std::to_string(low) + ", " + std::to_string(high) + "]");
  return it->second;
}

void checkKnown(const ParameterSet& parameters, const std::string& classifier,
                const std::vector<std::string>& known)
{
  for (const auto& [key, value] : parameters)
    if (std::find(known.begin(), known.end(), key) == known.end())
      throw std::invalid_argument(classifier + ": unknown parameter '" + key + "'");
}

/// Squared distances from each query row to its nearest `count` rows of `reference`,
/// skipping the reference row with the same index when `skip_self`.
std::vector<std::vector<float>> nearestSquaredDistances(const FeatureMatrix& reference,
                                                        const FeatureMatrix& queries, int count,
                                                        bool skip_self = false)
{
  const Eigen::VectorXf ref_norms = reference.rowwise().squaredNorm();
  std::vector<std::vector<float>> result(static_cast<std::size_t>(queries.rows()));
  for (Eigen::Index q = 0; q < queries.rows(); ++q)
  {
    const Eigen::VectorXf d2 =
        (ref_norms.array() - 2.0f * (reference * queries.row(q).transpose()).array() +
         queries.row(q).squaredNorm())
            .max(0.0f);
    std::vector<float> best;
    for (Eigen::Index r = 0; r < d2.size(); ++r)
    {
      if (skip_self && r == q) continue;
      if (static_cast<int>(best.size()) < count || d2[r] < best.back())
      {
        best.insert(std::upper_bound(best.begin(), best.end(), d2[r]), d2[r]);
        if (static_cast<int>(best.size()) > count) best.pop_back();
      }
    }
    result[static_cast<std::size_t>(q)] = std::move(best);
  }
  return result;
}

double quantileOf(std::vector<double> values, double q)
{
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(q * static_cast<double>(values.size() - 1))];
}

/// The automatic distance threshold (parameter 0): 1.5 times the 95th percentile of the
/// training rows' own distances, so that defaults follow the features' scale.
double automaticThreshold(const std::vector<std::vector<float>>& squared_distances)
{
  std::vector<double> d;
  for (const auto& n : squared_distances)
    if (!n.empty()) d.push_back(std::sqrt(n[0]));
  return std::max(1.5 * quantileOf(d, 0.95), 1e-9);
}

/// Range of nearest-neighbour distances within the training data: the "logical range"
/// of distance thresholds.
std::pair<double, double> nnDistanceRange(const FeatureMatrix& positives)
{
  const auto nearest = nearestSquaredDistances(positives, positives, 1, true);
  std::vector<double> d;
  for (const auto& n : nearest)
    if (!n.empty()) d.push_back(std::sqrt(n[0]));
  if (d.empty()) return {1e-3, 1.0};
  std::sort(d.begin(), d.end());
  return {std::max(d[d.size() / 10], 1e-6), std::max(d.back() * 4.0, 2e-6)};
}

// --- One-class SVM with an RBF kernel (OpenCV's), bandwidth h: gamma = 1 / (2 h^2).
class OneClassSvm : public OneClassClassifier
{
 public:
  std::string name() const override { return "svm"; }
  void train(const FeatureMatrix& positives) override
  {
    svm_ = cv::ml::SVM::create();
    svm_->setType(cv::ml::SVM::ONE_CLASS);
    svm_->setKernel(cv::ml::SVM::RBF);
    svm_->setNu(nu_);
    // h = 0: scikit-learn's "scale" bandwidth, gamma = 1 / (features * variance).
    double h = h_;
    if (h <= 0.0)
    {
      const Eigen::ArrayXXf centred =
          positives.array().rowwise() - positives.colwise().mean().array();
      const double variance = std::max<double>(centred.square().mean(), 1e-12);
      h = std::sqrt(0.5 * static_cast<double>(positives.cols()) * variance);
    }
    effective_h_ = h;
    svm_->setGamma(1.0 / (2.0 * h * h));
    svm_->setTermCriteria(
        cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, 10000, 1e-6));
    cv::Mat labels = cv::Mat::ones(static_cast<int>(positives.rows()), 1, CV_32S);
    svm_->train(asCvMat(positives), cv::ml::ROW_SAMPLE, labels);
  }
  std::vector<double> decision(const FeatureMatrix& queries) const override
  {
    cv::Mat raw;
    svm_->predict(asCvMat(queries), raw, cv::ml::StatModel::RAW_OUTPUT);
    // OpenCV's raw one-class output is the decision function f(Z) = w.Phi(Z) - rho, > 0 inside
    // (checked by the test with a shifted distribution).
    std::vector<double> values(static_cast<std::size_t>(raw.rows));
    for (int i = 0; i < raw.rows; ++i) values[i] = raw.at<float>(i);
    return values;
  }
  ParameterSet parameters() const override
  {
    return {{"h", h_ > 0.0 ? h_ : effective_h_}, {"nu", nu_}};
  }
  void setParameters(const ParameterSet& p) override
  {
    checkKnown(p, name(), {"h", "nu"});
    h_ = require(p, name(), "h", 0.0, 1e9);
    nu_ = require(p, name(), "nu", 1e-4, 1.0);
  }
  std::vector<ParameterSet> parameterGrid(const FeatureMatrix& positives) const override
  {
    const auto [low, high] = nnDistanceRange(positives);
    std::vector<ParameterSet> grid;
    for (const double h : logspace(low, high, 12))
      for (const double nu : {0.01, 0.03, 0.05, 0.1, 0.2, 0.3})
        grid.push_back({{"h", h}, {"nu", nu}});
    return grid;
  }

 private:
  double h_ = 0.0;  ///< 0: automatic
  double effective_h_ = 0.0;
  double nu_ = 0.05;
  cv::Ptr<cv::ml::SVM> svm_;
};

// --- PCA: distance to the nearest training point in the retained subspace (OpenCV's PCA).
class PcaOneClass : public OneClassClassifier
{
 public:
  std::string name() const override { return "pca"; }
  void train(const FeatureMatrix& positives) override
  {
    const int kept =
        std::min<int>(components_, static_cast<int>(std::min(positives.cols(), positives.rows())));
    pca_ = cv::PCA(asCvMat(positives), cv::Mat(), cv::PCA::DATA_AS_ROW, std::max(kept, 1));
    cv::Mat projected = pca_.project(asCvMat(positives));
    projected_ = toEigen(projected);
    effective_threshold_ =
        threshold_ > 0.0
            ? threshold_
            : automaticThreshold(nearestSquaredDistances(projected_, projected_, 1, true));
  }
  std::vector<double> decision(const FeatureMatrix& queries) const override
  {
    const FeatureMatrix projected = toEigen(pca_.project(asCvMat(queries)));
    const auto nearest = nearestSquaredDistances(projected_, projected, 1);
    std::vector<double> values;
    for (const auto& n : nearest) values.push_back(effective_threshold_ - std::sqrt(n[0]));
    return values;
  }
  ParameterSet parameters() const override
  {
    return {{"components", static_cast<double>(components_)},
            {"d", threshold_ > 0.0 ? threshold_ : effective_threshold_}};
  }
  void setParameters(const ParameterSet& p) override
  {
    checkKnown(p, name(), {"components", "d"});
    components_ = static_cast<int>(require(p, name(), "components", 1, 10000));
    threshold_ = require(p, name(), "d", 0.0, 1e9);
  }
  std::vector<ParameterSet> parameterGrid(const FeatureMatrix& positives) const override
  {
    const auto [low, high] = nnDistanceRange(positives);
    std::vector<ParameterSet> grid;
    for (const int c : {2, 5, 10, 20})
      for (const double d : linspace(low, high, 20)) grid.push_back({{"components", c}, {"d", d}});
    return grid;
  }

 private:
  static FeatureMatrix toEigen(const cv::Mat& mat)
  {
    cv::Mat contiguous;
    mat.convertTo(contiguous, CV_32F);
    contiguous = contiguous.clone();
    return Eigen::Map<const FeatureMatrix>(contiguous.ptr<float>(), contiguous.rows,
                                           contiguous.cols);
  }
  int components_ = 10;
  double threshold_ = 0.0;  ///< 0: automatic
  double effective_threshold_ = 0.0;
  cv::PCA pca_;
  FeatureMatrix projected_;
};

// --- k-means: distance to the nearest of k centres (OpenCV's k-means).
class KMeansOneClass : public OneClassClassifier
{
 public:
  std::string name() const override { return "kmeans"; }
  void train(const FeatureMatrix& positives) override
  {
    const int k = std::max(1, std::min<int>(k_, static_cast<int>(positives.rows())));
    cv::Mat labels, centres;
    cv::setRNGSeed(1);
    cv::kmeans(asCvMat(positives), k, labels,
               cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-4), 3,
               cv::KMEANS_PP_CENTERS, centres);
    centres_ = Eigen::Map<const FeatureMatrix>(centres.ptr<float>(), centres.rows, centres.cols);
    effective_threshold_ =
        threshold_ > 0.0 ? threshold_
                         : automaticThreshold(nearestSquaredDistances(centres_, positives, 1));
  }
  std::vector<double> decision(const FeatureMatrix& queries) const override
  {
    const auto nearest = nearestSquaredDistances(centres_, queries, 1);
    std::vector<double> values;
    for (const auto& n : nearest) values.push_back(effective_threshold_ - std::sqrt(n[0]));
    return values;
  }
  ParameterSet parameters() const override
  {
    return {{"k", static_cast<double>(k_)},
            {"d", threshold_ > 0.0 ? threshold_ : effective_threshold_}};
  }
  void setParameters(const ParameterSet& p) override
  {
    checkKnown(p, name(), {"k", "d"});
    k_ = static_cast<int>(require(p, name(), "k", 1, 100000));
    threshold_ = require(p, name(), "d", 0.0, 1e9);
  }
  std::vector<ParameterSet> parameterGrid(const FeatureMatrix& positives) const override
  {
    const auto [low, high] = nnDistanceRange(positives);
    std::vector<ParameterSet> grid;
    for (const int k : {5, 10, 20, 40})
      for (const double d : linspace(low, high * 2, 20)) grid.push_back({{"k", k}, {"d", d}});
    return grid;
  }

 private:
  int k_ = 20;
  double threshold_ = 0.0;  ///< 0: automatic
  double effective_threshold_ = 0.0;
  FeatureMatrix centres_;
};

// --- Nearest-neighbour ratio: D(N1) / D(N2) < d. No training beyond keeping the data.
class NnRatioOneClass : public OneClassClassifier
{
 public:
  std::string name() const override { return "nnratio"; }
  void train(const FeatureMatrix& positives) override { data_ = positives; }
  std::vector<double> decision(const FeatureMatrix& queries) const override
  {
    const auto nearest = nearestSquaredDistances(data_, queries, 2);
    std::vector<double> values;
    for (const auto& n : nearest)
    {
      const double ratio = n.size() < 2 || n[1] <= 0.0f ? 1.0 : std::sqrt(n[0] / n[1]);
      values.push_back(threshold_ - ratio);
    }
    return values;
  }
  ParameterSet parameters() const override { return {{"d", threshold_}}; }
  void setParameters(const ParameterSet& p) override
  {
    checkKnown(p, name(), {"d"});
    threshold_ = require(p, name(), "d", 0.0, 1.0);
  }
  std::vector<ParameterSet> parameterGrid(const FeatureMatrix&) const override
  {
    std::vector<ParameterSet> grid;
    for (const double d : linspace(0.05, 1.0, 40)) grid.push_back({{"d", d}});
    return grid;
  }

 private:
  double threshold_ = 0.95;
  FeatureMatrix data_;
};

// --- Multivariate Gaussian density, compared in log space (a 75-dimensional density
// underflows doubles). The covariance gets a ridge since scans rarely span all dimensions.
class GaussianOneClass : public OneClassClassifier
{
 public:
  std::string name() const override { return "gaussian"; }
  void train(const FeatureMatrix& positives) override
  {
    const Eigen::MatrixXd data = positives.cast<double>();
    mean_ = data.colwise().mean();
    const Eigen::MatrixXd centred = data.rowwise() - mean_.transpose();
    Eigen::MatrixXd covariance =
        centred.transpose() * centred / std::max<double>(1.0, data.rows() - 1.0);
    const double scale = std::max(covariance.diagonal().mean(), 1e-9);
    covariance.diagonal().array() += ridge_ * scale;
    cholesky_.compute(covariance);
    const Eigen::MatrixXd l = cholesky_.matrixL();
    log_normaliser_ = -0.5 * data.cols() * std::log(2.0 * M_PI) - l.diagonal().array().log().sum();
    if (automatic_threshold_)
    {
      // Below the 2nd percentile of the training rows' own log-densities by half their spread.
      log_threshold_ = 0.0;
      const std::vector<double> own = decision(positives);
      const double low = quantileOf(own, 0.02);
      log_threshold_ = low - 0.5 * (quantileOf(own, 0.5) - low);
    }
  }
  std::vector<double> decision(const FeatureMatrix& queries) const override
  {
    std::vector<double> values;
    for (Eigen::Index q = 0; q < queries.rows(); ++q)
    {
      const Eigen::VectorXd centred = queries.row(q).cast<double>().transpose() - mean_;
      const Eigen::VectorXd solved = cholesky_.matrixL().solve(centred);
      values.push_back(log_normaliser_ - 0.5 * solved.squaredNorm() - log_threshold_);
    }
    return values;
  }
  ParameterSet parameters() const override
  {
    return {{"log_d", log_threshold_}, {"ridge", ridge_}};
  }
  void setParameters(const ParameterSet& p) override
  {
    checkKnown(p, name(), {"log_d", "ridge"});
    automatic_threshold_ = false;
    log_threshold_ = require(p, name(), "log_d", -1e9, 1e9);
    ridge_ = require(p, name(), "ridge", 1e-6, 100.0);
  }
  std::vector<ParameterSet> parameterGrid(const FeatureMatrix& positives) const override
  {
    std::vector<ParameterSet> grid;
    for (const double ridge : {0.01, 0.1, 1.0})
    {
      GaussianOneClass probe;
      probe.ridge_ = ridge;
      probe.automatic_threshold_ = false;
      probe.log_threshold_ = 0.0;
      probe.train(positives);
      std::vector<double> own = probe.decision(positives);
      std::sort(own.begin(), own.end());
      const double low = own.front() - (own.back() - own.front());
      for (const double d : linspace(low, own.back(), 25))
        grid.push_back({{"log_d", d}, {"ridge", ridge}});
    }
    return grid;
  }

 private:
  double log_threshold_ = 0.0;
  bool automatic_threshold_ = true;  ///< until set: from the training data
  double ridge_ = 0.1;
  Eigen::VectorXd mean_;
  Eigen::LLT<Eigen::MatrixXd> cholesky_;
  double log_normaliser_ = 0.0;
};
}  // namespace

const std::vector<std::string>& oneClassClassifierNames()
{
  static const std::vector<std::string> names{"svm", "pca", "kmeans", "nnratio", "gaussian"};
  return names;
}

std::unique_ptr<OneClassClassifier> makeOneClassClassifier(const std::string& name)
{
  if (name == "svm") return std::make_unique<OneClassSvm>();
  if (name == "pca") return std::make_unique<PcaOneClass>();
  if (name == "kmeans") return std::make_unique<KMeansOneClass>();
  if (name == "nnratio") return std::make_unique<NnRatioOneClass>();
  if (name == "gaussian") return std::make_unique<GaussianOneClass>();
  throw std::invalid_argument("unknown one-class classifier '" + name +
                              "' (use svm, pca, kmeans, nnratio or gaussian)");
}

}  // namespace wifi_map_merge
