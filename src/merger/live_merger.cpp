#include "wifi_map_merge/merger/live_merger.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <set>
#include <stdexcept>
#include <utility>

namespace wifi_map_merge::merger
{
namespace
{
constexpr std::size_t kGrowthRereadsPerMerge = 2;

/// Training and preparing models leave the cores to the merge thread first: its latency is
/// what the robots wait for, and a full training at 100x takes seconds of both cores. On Linux
/// the nice value is the thread's own (setpriority of its tid), and threads it starts (the
/// forest's) inherit it.
constexpr int kBackgroundNice = 10;

void runInBackground()
{
#ifdef __linux__
  setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), kBackgroundNice);
#endif
}

double secondsSince(SteadyTime start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}
}  // namespace

void LiveMergerOptions::validate() const
{
  if (!(min_train_interval >= 0.0))
    throw std::invalid_argument("min_train_interval must be >= 0 seconds, got " +
                                std::to_string(min_train_interval));
  if (training_threads < 1) throw std::invalid_argument("training_threads must be >= 1, got 0");
  if (!(min_merge_interval >= 0.0))
    throw std::invalid_argument("min_merge_interval must be >= 0 seconds, got " +
                                std::to_string(min_merge_interval));
  engine.validate();
}

LiveMerger::LiveMerger(const LiveMergerOptions& options, SnapshotCallback on_snapshot,
                       ErrorCallback on_error)
    : options_(options), on_snapshot_(std::move(on_snapshot)), on_error_(std::move(on_error))
{
  options_.validate();
  last_input_ = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < options_.training_threads; ++i)
    train_threads_.emplace_back(
        [this]
        {
          runInBackground();
          trainLoop();
        });
  merge_thread_ = std::thread([this] { mergeLoop(); });
  prepare_thread_ = std::thread(
      [this]
      {
        runInBackground();
        prepareLoop();
      });
}

LiveMerger::~LiveMerger()
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  train_wake_.notify_all();
  merge_wake_.notify_all();
  prepare_wake_.notify_all();
  idle_.notify_all();
  for (std::thread& thread : train_threads_) thread.join();
  merge_thread_.join();
  prepare_thread_.join();
}

void LiveMerger::addVertices(const std::string& appearance_map,
                             const std::vector<AppearanceVertex>& vertices,
                             const std::vector<AppearanceEdge>& edges, SteadyTime receipt)
{
  std::vector<std::string> errors;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ReceivedGraph& graph = graphs_[appearance_map];
    std::set<VertexId> known;
    for (const AppearanceVertex& v : graph.vertices) known.insert(v.id);
    Pending pending{appearance_map, {}, {}, receipt};
    for (const AppearanceVertex& v : vertices)
    {
      if (known.count(v.id))
      {
        errors.push_back("appearance map '" + appearance_map + "': vertex " + std::to_string(v.id) +
                         " received again; the first copy is kept");
        continue;
      }
      known.insert(v.id);
      pending.vertices.push_back(v);
    }
    // The engine refuses a whole call for one bad edge: drop only that edge, and say so.
    for (const AppearanceEdge& e : edges)
    {
      if (!known.count(e.source) || !known.count(e.target) || !(e.weight > 0.0) ||
          e.source == e.target)
      {
        errors.push_back("appearance map '" + appearance_map + "': edge " +
                         std::to_string(e.source) + "-" + std::to_string(e.target) + " (weight " +
                         std::to_string(e.weight) +
                         ") joins an unknown vertex or has a weight <= 0; edge dropped");
        continue;
      }
      pending.edges.push_back(e);
    }
    graph.vertices.insert(graph.vertices.end(), pending.vertices.begin(), pending.vertices.end());
    graph.edges.insert(graph.edges.end(), pending.edges.begin(), pending.edges.end());
    stats_.vertices += pending.vertices.size();
    stats_.errors += errors.size();
    pending_.push_back(std::move(pending));
    last_input_ = std::chrono::steady_clock::now();
  }
  merge_wake_.notify_one();
  for (const std::string& error : errors) on_error_(error);
}

void LiveMerger::requestFullMerge()
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    full_requested_ = true;
  }
  merge_wake_.notify_one();
}

void LiveMerger::clearAppearanceMaps()
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    graphs_.clear();
    pending_.clear();
    full_requested_ = true;  // the incremental merger still holds the old vertices
    last_input_ = std::chrono::steady_clock::now();
  }
  merge_wake_.notify_one();
}

bool LiveMerger::waitForFullMerge(double timeout_seconds)
{
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(timeout_seconds));
  std::unique_lock<std::mutex> lock(mutex_);
  const std::uint64_t before = stats_.full_merges;
  full_requested_ = true;
  merge_wake_.notify_one();
  while (true)
  {
    const bool settled = idle_.wait_until(
        lock, deadline, [&] { return stopping_ || (quiet() && !full_requested_); });
    if (!settled || stopping_) return false;
    if (stats_.full_merges > before && !dirty_) return true;
    // Input arrived after the full merge (merged incrementally): merge from scratch again.
    full_requested_ = true;
    merge_wake_.notify_one();
  }
}

void LiveMerger::setOptions(const LiveMergerOptions& options, bool retrain)
{
  options.validate();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    options_ = options;
    full_requested_ = true;
    if (retrain)
    {
      for (const auto& [name, map] : trained_maps_)
      {
        if (!to_train_.count(name))  // a newer map already queued wins
        {
          QueuedMap queued;
          queued.name = name;
          queued.whole = map;
          to_train_.emplace(name, std::move(queued));
        }
        last_trained_.erase(name);  // not held back by min_train_interval
      }
      // Nor is it extended from a model of the old options (one in training now included):
      // each trains in full first.
      fully_trained_scans_.clear();
      ++options_generation_;
    }
  }
  train_wake_.notify_one();
  merge_wake_.notify_one();
}

LiveMergerOptions LiveMerger::options() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return options_;
}

std::shared_ptr<const MergeSnapshot> LiveMerger::latest() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return latest_;
}

std::map<std::string, ReceivedGraph> LiveMerger::graphs() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return graphs_;
}

LiveMergerStats LiveMerger::stats() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

std::unique_ptr<Merger> LiveMerger::buildFromScratch(
    const std::map<std::string, std::shared_ptr<const GridModel>>& models)
{
  std::map<std::string, ReceivedGraph> graphs;
  EngineOptions engine;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    graphs = graphs_;
    engine = options_.engine;
  }
  auto merger = std::make_unique<Merger>(engine);
  // A grown appearance map's estimates are re-read a couple of grid maps at a time: each
  // re-read may evaluate its whole column again, and the vertices of every other robot wait
  // for the merge that does it.
  merger->setGrowthRereadsPerMerge(kGrowthRereadsPerMerge);
  for (const auto& [name, model] : models) merger->setGridModel(model);
  // The order `wmm merge` reads a dataset in: vertices by id, edges as (smaller, larger) id.
  for (auto& [name, graph] : graphs)
  {
    std::sort(graph.vertices.begin(), graph.vertices.end(),
              [](const AppearanceVertex& a, const AppearanceVertex& b) { return a.id < b.id; });
    for (AppearanceEdge& e : graph.edges)
      if (e.source > e.target) std::swap(e.source, e.target);
    std::sort(graph.edges.begin(), graph.edges.end(),
              [](const AppearanceEdge& a, const AppearanceEdge& b)
              { return std::tie(a.source, a.target) < std::tie(b.source, b.target); });
    merger->addVertices(name, graph.vertices, graph.edges);
  }
  return merger;
}

bool LiveMerger::mergeOnce(
    bool full, const std::vector<Pending>& pending,
    const std::map<std::string, std::shared_ptr<const GridModel>>& new_models,
    std::map<std::string, Prepared> prepared)
{
  std::vector<SteadyTime> receipts;
  for (const Pending& p : pending) receipts.push_back(p.receipt);
  // A prepared model is swapped in when it is still the newest of its map and was evaluated
  // on this merger; a retrained one goes to the prepare thread with a snapshot of it.
  for (auto& [name, p] : prepared)
    if (merger_ && !full && p.generation == generation_ && models_[name] == p.model.model())
    {
      merger_->setGridModel(std::move(p.model));
      ++adopted_;
    }
  std::shared_ptr<const std::vector<AppearanceSnapshot>> maps;
  for (const auto& [name, model] : new_models)
  {
    models_[name] = model;
    if (!merger_ || full) continue;
    // Extended from the model the merger holds: it re-reads only what the new scans change.
    if (model->growth() && merger_->gridModel(name) == model->growth()->base.lock())
    {
      merger_->setGridModel(model);
      continue;
    }
    if (!maps) maps = std::make_shared<const std::vector<AppearanceSnapshot>>(merger_->snapshot());
    PrepareJob job{model, maps, merger_->options(), generation_};
    std::lock_guard<std::mutex> lock(mutex_);
    to_prepare_.push_back(std::move(job));
    prepare_wake_.notify_one();
  }
  bool merged_fully = false;
  try
  {
    if (full || !merger_)
    {
      merger_ = buildFromScratch(models_);  // holds every pending vertex already
      ++generation_;
      merged_fully = full;
    }
    else
    {
      for (const Pending& p : pending) merger_->addVertices(p.map, p.vertices, p.edges);
    }
    if (!models_.empty()) merger_->merge();
    rereads_due_ = merger_->growthRereadsDue();
    publish(*merger_, merged_fully, std::move(receipts));
  }
  catch (const std::exception& e)
  {
    // Everything received stays in graphs_; the next full merge starts over from it.
    merger_.reset();
    on_error_(std::string("merge failed: ") + e.what() +
              "; retrying from scratch on the next input");
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.errors;
  }
  return merged_fully;
}

void LiveMerger::mergeLoop()
{
  SteadyTime last_merge = std::chrono::steady_clock::now() - std::chrono::hours(1);
  std::unique_lock<std::mutex> lock(mutex_);
  while (true)
  {
    const auto idle_due = [&]
    {
      return dirty_ && options_.idle_full_merge_delay > 0.0 && quiet() &&
             secondsSince(last_input_) >= options_.idle_full_merge_delay;
    };
    const auto rate_ok = [&] { return secondsSince(last_merge) >= options_.min_merge_interval; };
    const auto ready = [&]
    {
      return stopping_ || full_requested_ || !new_models_.empty() || !prepared_.empty() ||
             ((!pending_.empty() || rereads_due_) && rate_ok()) || idle_due();
    };
    while (!ready())
    {
      // Wake for the rate limit or the idle delay, whichever comes first.
      double wait = 1.0;
      if (!pending_.empty() || rereads_due_)
        wait = std::min(wait, options_.min_merge_interval - secondsSince(last_merge));
      if (dirty_ && options_.idle_full_merge_delay > 0.0)
        wait = std::min(wait, options_.idle_full_merge_delay - secondsSince(last_input_));
      merge_wake_.wait_for(lock, std::chrono::duration<double>(std::max(wait, 0.001)));
    }
    if (stopping_) return;
    const bool full = full_requested_ || idle_due();
    full_requested_ = false;
    std::vector<Pending> pending = std::move(pending_);
    pending_.clear();
    std::map<std::string, std::shared_ptr<const GridModel>> new_models = std::move(new_models_);
    new_models_.clear();
    std::map<std::string, Prepared> prepared = std::move(prepared_);
    prepared_.clear();
    merging_ = true;
    lock.unlock();

    const bool merged_fully = mergeOnce(full, pending, new_models, std::move(prepared));
    last_merge = std::chrono::steady_clock::now();
    lock.lock();
    merging_ = false;
    ++stats_.merges;
    stats_.prepared_models += std::exchange(adopted_, 0);
    if (merged_fully)
    {
      ++stats_.full_merges;
      dirty_ = false;
    }
    else if (merger_)
    {
      dirty_ = true;
    }
    idle_.notify_all();
  }
}

void LiveMerger::publish(Merger& merger, bool full, std::vector<SteadyTime> receipts)
{
  auto snapshot = std::make_shared<MergeSnapshot>();
  snapshot->full = full;
  snapshot->receipts = std::move(receipts);
  snapshot->stage_times = merger.stageTimes();
  for (const auto& [name, model] : models_) snapshot->grid_maps.push_back(name);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    snapshot->revision = ++revision_;
    for (const auto& [name, graph] : graphs_)
    {
      snapshot->edges[name] = graph.edges;
      snapshot->vertices += graph.vertices.size();
    }
  }
  if (!models_.empty())
  {
    snapshot->placements = merger.placements();
    snapshot->summaries = merger.overlapSummaries();
  }
  else
  {
    // No grid map yet: every vertex is known but undecided (reported as such, not as outside).
    for (const auto& [name, graph] : graphs())
      for (const AppearanceVertex& v : graph.vertices)
      {
        VertexPlacement p;
        p.appearance_map = name;
        p.id = v.id;
        snapshot->placements.push_back(p);
      }
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    latest_ = snapshot;
  }
  on_snapshot_(snapshot);
}

}  // namespace wifi_map_merge::merger
