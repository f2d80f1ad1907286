// The merger's runtime knobs: checks and conversions (free functions, tested alone), the
// dynamic_reconfigure server, and how MergerRos applies a change.
#include "wifi_map_merge/merger/merger_reconfigure.h"

#include <dynamic_reconfigure/server.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "merger_helpers.h"
#include "wifi_map_merge/MergerConfig.h"
#include "wifi_map_merge/merger/merger_ros.h"

namespace wifi_map_merge::merger
{
namespace
{
std::string number(double value)
{
  std::ostringstream text;
  text << value;
  return text.str();
}

/// The start-up parameters' ranges (merger_params.cpp, EngineOptions::validate).
void check(const std::string& name, double value, bool ok, const std::string& range)
{
  if (!std::isfinite(value) || !ok)
    throw std::invalid_argument("parameter ~" + name + ": must be a number " + range + ", got " +
                                number(value));
}

/// A knob: its name, its field among the knobs and in the generated MergerConfig.
struct Knob
{
  const char* name;
  double RuntimeKnobs::*field;
  double MergerConfig::*config;
};
constexpr Knob kKnobs[] = {
    {"min_merge_interval", &RuntimeKnobs::min_merge_interval, &MergerConfig::min_merge_interval},
    {"min_train_interval", &RuntimeKnobs::min_train_interval, &MergerConfig::min_train_interval},
    {"smoothing_strength", &RuntimeKnobs::smoothing_strength, &MergerConfig::smoothing_strength},
    {"boundary_quantile", &RuntimeKnobs::boundary_quantile, &MergerConfig::boundary_quantile},
    {"vertex_scale", &RuntimeKnobs::vertex_scale, &MergerConfig::vertex_scale}};

MergerConfig toConfig(const RuntimeKnobs& knobs)
{
  MergerConfig config = MergerConfig::__getDefault__();
  for (const Knob& knob : kKnobs) config.*knob.config = knobs.*knob.field;
  return config;
}

RuntimeKnobs fromConfig(const MergerConfig& config)
{
  RuntimeKnobs knobs;
  for (const Knob& knob : kKnobs) knobs.*knob.field = config.*knob.config;
  return knobs;
}
}  // namespace

RuntimeKnobs knobsOf(const LiveMergerOptions& live, double vertex_scale)
{
  RuntimeKnobs knobs;
  knobs.min_merge_interval = live.min_merge_interval;
  knobs.min_train_interval = live.min_train_interval;
  knobs.smoothing_strength = live.engine.overlap.smoothing_strength;
  knobs.boundary_quantile = live.engine.overlap.boundary_quantile;
  knobs.vertex_scale = vertex_scale;
  return knobs;
}

LiveMergerOptions withKnobs(const LiveMergerOptions& live, const RuntimeKnobs& knobs)
{
  check("min_merge_interval", knobs.min_merge_interval, knobs.min_merge_interval >= 0.0, ">= 0");
  check("min_train_interval", knobs.min_train_interval, knobs.min_train_interval >= 0.0, ">= 0");
  check("smoothing_strength", knobs.smoothing_strength, knobs.smoothing_strength >= 0.0, ">= 0");
  check("boundary_quantile", knobs.boundary_quantile,
        knobs.boundary_quantile > 0.0 && knobs.boundary_quantile < 1.0, "in (0, 1)");
  check("vertex_scale", knobs.vertex_scale, knobs.vertex_scale > 0.0, "> 0");
  LiveMergerOptions out = live;
  out.min_merge_interval = knobs.min_merge_interval;
  out.min_train_interval = knobs.min_train_interval;
  out.engine.overlap.smoothing_strength = knobs.smoothing_strength;
  out.engine.overlap.boundary_quantile = knobs.boundary_quantile;
  out.validate();  // the engine's own checks, as at start-up
  return out;
}

bool needsRetraining(const RuntimeKnobs& before, const RuntimeKnobs& after)
{
  return before.boundary_quantile != after.boundary_quantile;
}

std::string describeChanges(const RuntimeKnobs& before, const RuntimeKnobs& after)
{
  std::string out;
  for (const Knob& knob : kKnobs)
    if (before.*knob.field != after.*knob.field)
      out += (out.empty() ? "" : ", ") + std::string(knob.name) + " " + number(before.*knob.field) +
             " -> " + number(after.*knob.field);
  return out;
}

diagnostic_msgs::DiagnosticStatus runtimeParametersStatus(const RuntimeKnobs& in_force,
                                                          const std::string& last_refusal)
{
  diagnostic_msgs::DiagnosticStatus status;
  status.name = "runtime parameters";
  for (const Knob& knob : kKnobs)
    status.values.push_back(keyValue(knob.name, number(in_force.*knob.field)));
  if (last_refusal.empty())
  {
    status.level = diagnostic_msgs::DiagnosticStatus::OK;
    status.message = "in force (dynamic_reconfigure)";
  }
  else
  {
    status.level = diagnostic_msgs::DiagnosticStatus::WARN;
    status.message = "last change refused: " + last_refusal;
    status.values.push_back(keyValue("last refusal", last_refusal));
  }
  return status;
}

// -------------------------------------------------------------------------------------------
struct MergerReconfigure::Server
{
  explicit Server(const ros::NodeHandle& pnh) : server(mutex, pnh) {}
  boost::recursive_mutex mutex;
  dynamic_reconfigure::Server<MergerConfig> server;
  RuntimeKnobs applied;
};

MergerReconfigure::MergerReconfigure(const ros::NodeHandle& pnh, const RuntimeKnobs& initial,
                                     Apply apply)
    : server_(std::make_unique<Server>(pnh))
{
  // The server starts from the parameter server or the .cfg defaults: the values in force are
  // the start-up parameters'.
  server_->applied = initial;
  server_->server.updateConfig(toConfig(initial));
  Server* server = server_.get();
  server_->server.setCallback(
      [server, apply](MergerConfig& config, std::uint32_t)
      {
        const RuntimeKnobs wanted = fromConfig(config);
        if (apply(wanted).empty())
          server->applied = wanted;
        else
          config = toConfig(server->applied);  // what the client gets back: nothing changed
      });
}

MergerReconfigure::~MergerReconfigure() = default;

// -------------------------------------------------------------------------------------------
void MergerRos::startReconfigure()
{
  double scale;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    scale = params_.vertex_scale;
  }
  reconfigure_ = std::make_unique<MergerReconfigure>(pnh_, knobsOf(live_->options(), scale),
                                                     [this](const RuntimeKnobs& knobs)
                                                     { return applyKnobs(knobs); });
}

std::string MergerRos::applyKnobs(const RuntimeKnobs& wanted)
{
  const LiveMergerOptions current = live_->options();
  RuntimeKnobs before;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    before = knobsOf(current, params_.vertex_scale);
  }
  std::string refusal;
  try
  {
    const LiveMergerOptions next = withKnobs(current, wanted);
    const std::string changes = describeChanges(before, wanted);
    if (!changes.empty())
    {
      const bool retrain = needsRetraining(before, wanted);
      live_->setOptions(next, retrain);
      {
        std::lock_guard<std::mutex> lock(state_mutex_);
        params_.vertex_scale = wanted.vertex_scale;
      }
      ROS_INFO("merger: dynamic_reconfigure: %s; in force from the next merge%s", changes.c_str(),
               retrain ? " (the grid maps are trained again first)" : "");
    }
  }
  catch (const std::invalid_argument& error)
  {
    refusal = error.what();
    ROS_ERROR("merger: dynamic_reconfigure refused: %s; nothing changed", refusal.c_str());
  }
  RuntimeKnobs in_force;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    in_force = knobsOf(live_->options(), params_.vertex_scale);
  }
  diagnostics_->setRuntimeParameters(runtimeParametersStatus(in_force, refusal));
  return refusal;
}

}  // namespace wifi_map_merge::merger
