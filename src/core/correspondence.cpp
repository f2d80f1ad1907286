#include "wifi_map_merge/core/correspondence.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wifi_map_merge
{
double Gmm::pdf(const Eigen::Vector2d& point) const
{
  const double inv_two_var = 1.0 / (2.0 * sigma * sigma);
  const double norm = 1.0 / (2.0 * M_PI * sigma * sigma);
  double sum = 0.0;
  for (const GmmComponent& c : components)
    sum += c.weight * std::exp(-(point - c.mean).squaredNorm() * inv_two_var);
  return norm * sum;
}

double Gmm::totalWeight() const
{
  double total = 0.0;
  for (const GmmComponent& c : components) total += c.weight;
  return total;
}

void Gmm::normalise()
{
  const double total = totalWeight();
  if (total <= 0.0) return;
  for (GmmComponent& c : components) c.weight /= total;
}

Eigen::Vector2d Gmm::weightedMean() const
{
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (const GmmComponent& c : components) sum += c.weight * c.mean;
  const double total = totalWeight();
  return total > 0.0 ? Eigen::Vector2d(sum / total) : sum;
}

Gmm buildGmm(const Eigen::Ref<const Eigen::VectorXf>& votes,
             const std::vector<Eigen::Vector2d>& centroids, double sigma)
{
  Gmm gmm;
  gmm.sigma = sigma;
  for (Eigen::Index j = 0; j < votes.size(); ++j)
    if (votes[j] > 0.0f)
      gmm.components.push_back(GmmComponent{static_cast<int>(j),
                                            centroids[static_cast<std::size_t>(j)],
                                            static_cast<double>(votes[j])});
  return gmm;
}

double defaultGmmSigma(const std::vector<Eigen::Vector2d>& centroids)
{
  if (centroids.size() < 2) return 1.0;
  std::vector<double> nearest;
  for (std::size_t a = 0; a < centroids.size(); ++a)
  {
    double best = std::numeric_limits<double>::max();
    for (std::size_t b = 0; b < centroids.size(); ++b)
      if (a != b) best = std::min(best, (centroids[a] - centroids[b]).squaredNorm());
    nearest.push_back(std::sqrt(best));
  }
  std::nth_element(nearest.begin(), nearest.begin() + nearest.size() / 2, nearest.end());
  return std::max(nearest[nearest.size() / 2], 1e-3);
}

}  // namespace wifi_map_merge
