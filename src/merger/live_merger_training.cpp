// LiveMerger's training threads: a changed WiFi map is trained again, or extended when it only
// grew by a few scans since its last full training (GridModel::extend).
#include <algorithm>
#include <iterator>
#include <utility>

#include "wifi_map_merge/merger/live_merger.h"

namespace wifi_map_merge::merger
{
bool LiveMerger::knownVersionHolds(const PackedWifiMap& map) const
{
  const auto queued = to_train_.find(map.name());
  const auto known = trained_maps_.find(map.name());
  const PackedWifiMap* base = known != trained_maps_.end() ? &known->second : nullptr;
  if (queued == to_train_.end())
    return base && base->size() >= map.size() && base->sameScans(0, map, 0, map.size());
  const QueuedMap& newest = queued->second;
  if (!newest.appended)
    return newest.whole.size() >= map.size() && newest.whole.sameScans(0, map, 0, map.size());
  // The newest version is base and the scans appended to it, when base is their base (not a
  // version in training).
  if (!base || newest.base_scans != base->size() || newest.scans() < map.size()) return false;
  const std::size_t in_base = std::min(base->size(), map.size());
  return base->sameScans(0, map, 0, in_base) &&
         map.sameScans(in_base, newest.appended_scans, 0, map.size() - in_base);
}

bool LiveMerger::skipUnchanged(const PackedWifiMap& map)
{
  if (!knownVersionHolds(map)) return false;
  ++stats_.trainings_skipped;
  return true;
}

bool LiveMerger::setGridMap(const GridWifiMap& map)
{
  return setGridMap(PackedWifiMap(map));  // packed outside the lock
}

bool LiveMerger::setGridMap(GridWifiMap&& map)
{
  PackedWifiMap packed(map);
  map = GridWifiMap();  // taken: its strings freed before the training needs memory
  return setGridMap(std::move(packed));
}

bool LiveMerger::setGridMap(PackedWifiMap&& map)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (skipUnchanged(map)) return false;
  queueForTraining(std::move(map));
  return true;
}

void LiveMerger::queueForTraining(PackedWifiMap&& map)
{
  const std::string name = map.name();
  QueuedMap queued;
  queued.name = name;
  queued.whole = std::move(map);
  to_train_[name] = std::move(queued);
  last_input_ = std::chrono::steady_clock::now();
  train_wake_.notify_all();
}

bool LiveMerger::appendGridScans(const std::string& name, std::vector<GridScan>&& scans)
{
  std::lock_guard<std::mutex> lock(mutex_);
  auto queued = to_train_.find(name);
  if (queued == to_train_.end())
  {
    const auto training = in_training_.find(name);
    const auto known = trained_maps_.find(name);
    if (training == in_training_.end() && known == trained_maps_.end()) return false;
    QueuedMap appended;
    appended.name = name;
    appended.appended = true;
    appended.base_scans = training != in_training_.end() ? training->second : known->second.size();
    queued = to_train_.emplace(name, std::move(appended)).first;
  }
  stats_.scans_appended += scans.size();
  QueuedMap& newest = queued->second;
  if (newest.appended)
    newest.appended_scans.insert(newest.appended_scans.end(),
                                 std::make_move_iterator(scans.begin()),
                                 std::make_move_iterator(scans.end()));
  else
    newest.whole.append(scans);
  last_input_ = std::chrono::steady_clock::now();
  train_wake_.notify_all();
  return true;
}

std::map<std::string, LiveMerger::QueuedMap>::iterator LiveMerger::nextToTrain(SteadyTime& due)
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
        last == last_trained_.end() || extendable(it->first, it->second.scans())
            ? SteadyTime::min()
            : last->second + std::chrono::duration_cast<SteadyTime::duration>(
                                 std::chrono::duration<double>(options_.min_train_interval));
    if (at < due) due = at, next = it;
  }
  return next;
}

bool LiveMerger::extendable(const std::string& name, std::size_t scans) const
{
  if (options_.trainer) return false;  // an injected trainer trains every version
  const auto model = trained_models_.find(name);
  const auto previous = trained_maps_.find(name);
  const auto full = fully_trained_scans_.find(name);
  if (model == trained_models_.end() || previous == trained_maps_.end() ||
      full == fully_trained_scans_.end() || scans <= previous->second.size())
    return false;
  return static_cast<double>(scans - full->second) <=
         kExtendShare * static_cast<double>(full->second);
}

std::shared_ptr<const GridModel> LiveMerger::trainOrExtend(
    QueuedMap& queued, const std::shared_ptr<const GridModel>& base, const PackedWifiMap* previous,
    const EngineOptions& engine, bool& extended)
{
  extended = false;
  // Compared only when it could be extended: a 100x map's readings are millions.
  const auto grows = [&]
  {
    return queued.whole.size() > previous->size() &&
           queued.whole.sameScans(0, *previous, 0, previous->size());
  };
  if (base && previous && (queued.appended || grows()))
  {
    // An appended version holds only the scans after its base; a whole one holds them all.
    const std::vector<GridScan> sliced =
        queued.appended ? std::vector<GridScan>() : queued.whole.unpackScans(previous->size());
    if (auto model = GridModel::extend(base, queued.appended ? queued.appended_scans : sliced))
    {
      extended = true;
      return model;
    }
  }
  if (queued.appended)  // a full training needs the whole map: its base and the scans after it
  {
    queued.whole = *previous;
    queued.whole.append(queued.appended_scans);
    queued.appended_scans = {};
    queued.appended = false;
  }
  if (options_.trainer) return options_.trainer(queued.whole.unpack(), engine);
  return GridModel::train(queued.whole, engine);
}

void LiveMerger::keepModel(QueuedMap&& queued, std::shared_ptr<const GridModel> model,
                           bool extended, std::uint64_t generation)
{
  const std::string name = queued.name;
  new_models_[name] = model;
  trained_models_[name] = std::move(model);
  if (extended)
  {
    ++stats_.extensions;
    // The trained version is its base: an appended version holds only the scans after it, a
    // whole one (checked to begin with it) all of them.
    PackedWifiMap& held = trained_maps_.at(name);
    if (queued.appended)
      held.append(queued.appended_scans);
    else
      held = std::move(queued.whole);
  }
  else
  {
    // A model of options since replaced is not extended (setOptions' retrain).
    if (generation == options_generation_) fully_trained_scans_[name] = queued.whole.size();
    ++stats_.trainings;
    trained_maps_[name] = std::move(queued.whole);
  }
  last_input_ = std::chrono::steady_clock::now();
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
    QueuedMap queued = std::move(next->second);
    to_train_.erase(next);
    const std::string name = queued.name;
    // Only this thread changes this map's entries while it is in training; std::map keeps
    // the references valid while other maps' entries come and go.
    const auto known = trained_maps_.find(name);
    const PackedWifiMap* previous = known != trained_maps_.end() ? &known->second : nullptr;
    if (queued.appended && (!previous || previous->size() != queued.base_scans))
    {
      // The version these scans were appended to did not train (an error, reported then).
      stats_.appends_lost += queued.appended_scans.size();
      const std::string error = "grid map '" + name +
                                "': " + std::to_string(queued.appended_scans.size()) +
                                " appended scans lost (the version they extend did not train); "
                                "the next whole map brings them";
      lock.unlock();
      on_error_(error);  // as every callback, outside the lock
      lock.lock();
      idle_.notify_all();
      continue;
    }
    last_trained_[name] = std::chrono::steady_clock::now();
    const std::size_t scans = queued.scans();
    in_training_[name] = scans;
    ++training_;
    const EngineOptions engine = options_.engine;  // setOptions may change them meanwhile
    const std::uint64_t generation = options_generation_;
    std::shared_ptr<const GridModel> base;
    if (extendable(name, scans)) base = trained_models_.at(name);
    lock.unlock();
    std::shared_ptr<const GridModel> model;
    bool extended = false;
    std::string error;
    try
    {
      model = trainOrExtend(queued, base, previous, engine, extended);
    }
    catch (const std::exception& e)
    {
      error = "grid map '" + name + "' (" + std::to_string(scans) +
              " scans) cannot be trained: " + e.what() + "; its previous model, if any, is kept";
    }
    if (!error.empty()) on_error_(error);
    lock.lock();
    --training_;
    in_training_.erase(name);
    train_wake_.notify_all();  // a newer version of this map may wait for its turn
    if (model)
      keepModel(std::move(queued), std::move(model), extended, generation);
    else
      ++stats_.errors;
    merge_wake_.notify_one();
    idle_.notify_all();
  }
}

}  // namespace wifi_map_merge::merger
