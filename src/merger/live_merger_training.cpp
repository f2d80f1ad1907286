// LiveMerger's training threads: a changed WiFi map is trained again, or extended when it only
// grew by a few scans since its last full training (GridModel::extend).
#include <utility>

#include "wifi_map_merge/merger/live_merger.h"

namespace wifi_map_merge::merger
{
namespace
{
/// Whether the first `count` scans of a and b are equal (both have at least that many).
bool sameFirstScans(const GridWifiMap& a, const GridWifiMap& b, std::size_t count)
{
  for (std::size_t i = 0; i < count; ++i)
  {
    const GridScan& s = a.scans[i];
    const GridScan& t = b.scans[i];
    if (s.stamp != t.stamp || s.position != t.position || s.readings.size() != t.readings.size())
      return false;
    for (std::size_t j = 0; j < s.readings.size(); ++j)
      if (s.readings[j].bssid != t.readings[j].bssid || s.readings[j].rssi != t.readings[j].rssi)
        return false;
  }
  return true;
}

bool sameScans(const GridWifiMap& a, const GridWifiMap& b)
{
  return a.scans.size() == b.scans.size() && sameFirstScans(a, b, a.scans.size());
}

/// Whether `grown` is `map` with scans appended.
bool appendsTo(const GridWifiMap& map, const GridWifiMap& grown)
{
  return grown.scans.size() > map.scans.size() && sameFirstScans(map, grown, map.scans.size());
}
}  // namespace

bool LiveMerger::skipUnchanged(const GridWifiMap& map)
{
  const auto known = trained_maps_.find(map.name);
  const auto queued = to_train_.find(map.name);
  const GridWifiMap* newest = queued != to_train_.end()      ? &queued->second
                              : known != trained_maps_.end() ? &known->second
                                                             : nullptr;
  if (!newest || !sameScans(*newest, map)) return false;
  ++stats_.trainings_skipped;
  return true;
}

void LiveMerger::setGridMap(const GridWifiMap& map)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (!skipUnchanged(map)) queueForTraining(GridWifiMap(map));  // no copy of an unchanged map
}

void LiveMerger::setGridMap(GridWifiMap&& map)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (!skipUnchanged(map)) queueForTraining(std::move(map));
}

void LiveMerger::queueForTraining(GridWifiMap&& map)
{
  const std::string name = map.name;
  to_train_[name] = std::move(map);
  last_input_ = std::chrono::steady_clock::now();
  train_wake_.notify_all();
}

std::map<std::string, GridWifiMap>::iterator LiveMerger::nextToTrain(SteadyTime& due)
{
  // The map whose turn comes first: a map retrains at most every min_train_interval, and a
  // map another thread is training waits for it (the newest of its versions wins after).
  auto next = to_train_.end();
  due = SteadyTime::max();
  for (auto it = to_train_.begin(); it != to_train_.end(); ++it)
  {
    if (in_training_.count(it->first)) continue;
    const auto last = last_trained_.find(it->first);
    const SteadyTime at =
        last == last_trained_.end() || extendable(it->second)
            ? SteadyTime::min()
            : last->second + std::chrono::duration_cast<SteadyTime::duration>(
                                 std::chrono::duration<double>(options_.min_train_interval));
    if (at < due) due = at, next = it;
  }
  return next;
}

bool LiveMerger::extendable(const GridWifiMap& map) const
{
  if (options_.trainer) return false;  // an injected trainer trains every version
  const auto model = trained_models_.find(map.name);
  const auto previous = trained_maps_.find(map.name);
  const auto full = fully_trained_scans_.find(map.name);
  if (model == trained_models_.end() || previous == trained_maps_.end() ||
      full == fully_trained_scans_.end() || map.scans.size() <= previous->second.scans.size())
    return false;
  return static_cast<double>(map.scans.size() - full->second) <=
         kExtendShare * static_cast<double>(full->second);
}

std::shared_ptr<const GridModel> LiveMerger::trainOrExtend(
    const GridWifiMap& map, const std::shared_ptr<const GridModel>& base,
    const GridWifiMap* previous, const EngineOptions& engine, bool& extended)
{
  extended = false;
  if (base && previous && appendsTo(*previous, map))
  {
    const std::vector<GridScan> added(map.scans.begin() + static_cast<long>(previous->scans.size()),
                                      map.scans.end());
    if (auto model = GridModel::extend(base, added))
    {
      extended = true;
      return model;
    }
  }
  return options_.trainer ? options_.trainer(map, engine) : GridModel::train(map, engine);
}

void LiveMerger::trainLoop()
{
  std::unique_lock<std::mutex> lock(mutex_);
  while (true)
  {
    SteadyTime due;
    train_wake_.wait(lock, [&] { return stopping_ || nextToTrain(due) != to_train_.end(); });
    if (stopping_) return;
    if (due > std::chrono::steady_clock::now())
    {
      train_wake_.wait_until(lock, due);
      continue;
    }
    const auto next = nextToTrain(due);
    GridWifiMap map = std::move(next->second);
    to_train_.erase(next);
    last_trained_[map.name] = std::chrono::steady_clock::now();
    in_training_.insert(map.name);
    ++training_;
    const EngineOptions engine = options_.engine;  // setOptions may change them meanwhile
    const std::uint64_t generation = options_generation_;
    // Only this thread changes this map's entries while it is in training; std::map keeps
    // the reference valid while other maps' entries come and go.
    std::shared_ptr<const GridModel> base;
    const GridWifiMap* previous = nullptr;
    if (extendable(map))
    {
      base = trained_models_.at(map.name);
      previous = &trained_maps_.at(map.name);
    }
    lock.unlock();
    std::shared_ptr<const GridModel> model;
    bool extended = false;
    std::string error;
    try
    {
      model = trainOrExtend(map, base, previous, engine, extended);
    }
    catch (const std::exception& e)
    {
      error = "grid map '" + map.name + "' (" + std::to_string(map.scans.size()) +
              " scans) cannot be trained: " + e.what() + "; its previous model, if any, is kept";
    }
    if (!error.empty()) on_error_(error);
    lock.lock();
    --training_;
    in_training_.erase(map.name);
    train_wake_.notify_all();  // a newer version of this map may wait for its turn
    if (model)
    {
      new_models_[map.name] = model;
      trained_models_[map.name] = model;
      if (extended)
        ++stats_.extensions;
      else
      {
        // A model of options since replaced is not extended (setOptions' retrain).
        if (generation == options_generation_) fully_trained_scans_[map.name] = map.scans.size();
        ++stats_.trainings;
      }
      trained_maps_[map.name] = std::move(map);
      last_input_ = std::chrono::steady_clock::now();
    }
    else
    {
      ++stats_.errors;
    }
    merge_wake_.notify_one();
    idle_.notify_all();
  }
}

}  // namespace wifi_map_merge::merger
