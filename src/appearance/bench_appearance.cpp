// wmm_appearance_bench: speed of the appearance-graph builder as the graph grows, on a
// procedural camera route (no data files). Prints, at each checkpoint (default 250 and 2500
// images), the rate over all images so far and over the last 10 % of them: the second shows
// the cost of one more image in a graph of that size. Only AppearanceGraphBuilder calls are
// timed, not the rendering of the synthetic frames: in wall-clock time and in the process's
// CPU time (on a shared machine the second is the one that does not depend on the others).
//
// usage: wmm_appearance_bench [--images 250,2500] [--selection vocabulary|brute_force]
//                             [--threads N]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <opencv2/core.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "wifi_map_merge/appearance/graph_builder.h"
#include "wifi_map_merge/appearance/synthetic_scenes.h"

namespace
{
namespace app = wifi_map_merge::appearance;
using Clock = std::chrono::steady_clock;

struct Options
{
  std::vector<std::size_t> checkpoints{250, 2500};
  app::CandidateSelection selection = app::CandidateSelection::kVocabulary;
  int threads = 1;
};

Options parse(int argc, char** argv)
{
  Options options;
  for (int i = 1; i + 1 < argc; i += 2)
  {
    const std::string name = argv[i];
    const std::string value = argv[i + 1];
    if (name == "--images")
    {
      options.checkpoints.clear();
      std::stringstream list(value);
      for (std::string item; std::getline(list, item, ',');)
        options.checkpoints.push_back(std::stoul(item));
    }
    else if (name == "--selection")
      options.selection = app::parseCandidateSelection(value, "--selection");
    else if (name == "--threads")
      options.threads = std::stoi(value);
    else
      throw std::invalid_argument("unknown option " + name);
  }
  if ((argc - 1) % 2 != 0) throw std::invalid_argument("every option needs a value");
  std::sort(options.checkpoints.begin(), options.checkpoints.end());
  return options;
}
}  // namespace

int main(int argc, char** argv)
{
  Options options;
  try
  {
    options = parse(argc, argv);
  }
  catch (const std::exception& error)
  {
    std::cerr << "wmm_appearance_bench: " << error.what() << "\n";
    return 2;
  }
  cv::setNumThreads(options.threads);
  app::AppearanceOptions parameters;
  parameters.selection = options.selection;
  parameters.image_format = "none";
  app::AppearanceGraphBuilder builder(parameters);
  app::SyntheticRoute route(7);

  std::printf(
      "appearance bench: selection=%s threads=%d image=320x240 max_features=%d\n",
      options.selection == app::CandidateSelection::kVocabulary ? "vocabulary" : "brute_force",
      options.threads, parameters.features.max_features);
  const auto cpu_seconds = []
  {
    timespec now{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
    return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
  };
  std::vector<double> seconds_per_image, cpu_per_image;
  std::size_t next_checkpoint = 0;
  for (std::size_t i = 0; next_checkpoint < options.checkpoints.size(); ++i)
  {
    const cv::Mat frame = route.frame(i);
    const double stamp = static_cast<double>(i);
    const auto start = Clock::now();
    const double cpu_start = cpu_seconds();
    builder.addWifiScan(app::WifiScanSample{stamp - 0.2, {{"a4:2b:8c:01:02:03", -60.0}}});
    builder.addImage(stamp, frame);
    seconds_per_image.push_back(std::chrono::duration<double>(Clock::now() - start).count());
    cpu_per_image.push_back(cpu_seconds() - cpu_start);
    if (i + 1 < options.checkpoints[next_checkpoint]) continue;

    const std::size_t count = i + 1;
    const std::size_t window = std::max<std::size_t>(1, count / 10);
    double total = 0.0, recent = 0.0, cpu_total = 0.0, cpu_recent = 0.0;
    for (std::size_t k = 0; k < count; ++k)
    {
      total += seconds_per_image[k];
      cpu_total += cpu_per_image[k];
    }
    for (std::size_t k = count - window; k < count; ++k)
    {
      recent += seconds_per_image[k];
      cpu_recent += cpu_per_image[k];
    }
    const app::BuilderStatistics statistics = builder.statistics();
    std::printf(
        "images=%zu  images_per_second=%.2f  last_%zu_images_per_second=%.2f  "
        "images_per_cpu_second=%.2f  last_%zu_images_per_cpu_second=%.2f  edges=%zu  "
        "verifications_per_image=%.2f\n",
        count, count / total, window, window / recent, count / cpu_total, window,
        window / cpu_recent, statistics.edges,
        static_cast<double>(statistics.verifications) / count);
    std::fflush(stdout);
    ++next_checkpoint;
  }
  return 0;
}
