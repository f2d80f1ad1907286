#include "wifi_map_merge/grid_mapper/pipeline.h"

#include <filesystem>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/grid_mapper/conversions.h"
#include "wifi_map_merge/grid_mapper/map_files.h"

namespace wifi_map_merge
{
namespace grid_mapper
{
void validate(const PipelineOptions& params)
{
  auto require = [](bool ok, const std::string& message)
  {
    if (!ok) throw std::invalid_argument(message);
  };
  require(isValidMapName(params.map_name),
          "parameter ~map_name '" + params.map_name + "' must match [a-z0-9_]+");
  for (const auto& [name, frame] :
       {std::pair{"~map_frame", params.map_frame}, std::pair{"~odom_frame", params.odom_frame},
        std::pair{"~base_frame", params.base_frame}})
    require(!frame.empty() && frame.front() != '/',
            std::string("parameter ") + name + " must be a non-empty frame id without '/'");
  require(params.map_frame != params.odom_frame && params.odom_frame != params.base_frame &&
              params.map_frame != params.base_frame,
          "parameters ~map_frame, ~odom_frame and ~base_frame must be three different frames");
  require(!params.slam_config.empty() && std::filesystem::is_regular_file(params.slam_config),
          "parameter ~slam_config: cannot read the MRPT .ini '" + params.slam_config + "'");
  require(params.tf_timeout > 0.0, "parameter ~tf_timeout must be > 0 seconds");
  require(params.log_throttle_period >= 0.0, "parameter ~log_throttle_period must be >= 0");
  try
  {
    validate(params.wifi);
  }
  catch (const std::invalid_argument& error)
  {
    throw std::invalid_argument(std::string("parameter ~") + error.what());
  }
}

// ---------------------------------------------------------------------------------------------
void ThrottledReporter::report(Severity severity, const std::string& kind, double stamp,
                               const std::string& text)
{
  clock_ = std::max(clock_, stamp);
  auto [it, first] = kinds_.try_emplace(kind);
  Kind& state = it->second;
  if (!first && clock_ - state.last_reported < period_)
  {
    ++state.suppressed;
    return;
  }
  std::string line = text;
  if (state.suppressed > 0)
    line += " (" + std::to_string(state.suppressed) + " more like this since the last report)";
  state.last_reported = clock_;
  state.suppressed = 0;
  sink_(severity, line);
}

// ---------------------------------------------------------------------------------------------
namespace
{
std::string csvQuoted(const std::string& text)
{
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text)
  {
    if (c == '"') quoted += '"';
    quoted += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return quoted + "\"";
}

/// Splits one line of the WiFi journal, honouring double quotes (SSIDs may hold commas; the
/// core's splitCsv reads the contract's CSV, which has no quoted fields).
std::vector<std::string> splitQuotedCsv(const std::string& line)
{
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i)
  {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"')
      fields.back() += line[++i];
    else if (c == '"')
      quoted = !quoted;
    else if (c == ',' && !quoted)
      fields.emplace_back();
    else
      fields.back() += c;
  }
  return fields;
}

std::ofstream openFresh(const std::filesystem::path& path, const std::string& header)
{
  namespace fs = std::filesystem;
  if (fs::exists(path) && fs::file_size(path) > 0)
  {
    // Never overwrite what a crashed run left behind: it may be all that remains of it.
    for (int n = 1;; ++n)
    {
      fs::path aside = path;
      aside += ".previous-" + std::to_string(n);
      if (!fs::exists(aside))
      {
        fs::rename(path, aside);
        break;
      }
    }
  }
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write the journal " + path.string());
  out << header << "\n" << std::flush;
  return out;
}

double parseNumber(const std::string& text, const std::string& file, std::size_t line,
                   const std::string& column)
{
  try
  {
    std::size_t used = 0;
    const double value = std::stod(text, &used);
    if (used == text.size()) return value;
  }
  catch (const std::exception&)
  {
  }
  throw InputError(file, line, "column " + column + " is not a number: '" + text + "'");
}
}  // namespace

Journal::Journal(const std::string& directory)
{
  namespace fs = std::filesystem;
  fs::create_directories(directory);
  wifi_ = openFresh(fs::path(directory) / kWifiFile, "stamp,bssid,ssid,frequency,rssi");
  trajectory_ = openFresh(fs::path(directory) / kTrajectoryFile, "stamp,x,y,yaw,keyframe");
}

void Journal::append(const WifiScanRecord& scan)
{
  for (const auto& ap : scan.access_points)
    wifi_ << std::fixed << std::setprecision(6) << scan.stamp << "," << ap.bssid << ","
          << csvQuoted(ap.ssid) << "," << ap.frequency << "," << std::setprecision(1) << ap.rssi
          << "\n";
  wifi_ << std::flush;
}

void Journal::append(const SlamStep& step)
{
  trajectory_ << std::fixed << std::setprecision(6) << step.stamp << "," << step.pose.x << ","
              << step.pose.y << "," << step.pose.yaw << "," << step.keyframe << "\n"
              << std::flush;
}

WifiLog readJournal(const std::string& directory, const WifiLogOptions& params)
{
  namespace fs = std::filesystem;
  WifiLog log(params);
  log.setKeyframePose(0, Pose2D{});  // journaled poses are absolute: one identity anchor
  const std::string trajectory_file = (fs::path(directory) / Journal::kTrajectoryFile).string();
  std::ifstream trajectory(trajectory_file);
  if (!trajectory) throw InputError(trajectory_file, 0, "cannot read the file");
  std::string line;
  std::getline(trajectory, line);  // header
  for (std::size_t number = 2; std::getline(trajectory, line); ++number)
  {
    const auto fields = splitQuotedCsv(line);
    if (fields.size() < 4) throw InputError(trajectory_file, number, "needs stamp,x,y,yaw");
    const double stamp = parseNumber(fields[0], trajectory_file, number, "stamp");
    const Pose2D pose{parseNumber(fields[1], trajectory_file, number, "x"),
                      parseNumber(fields[2], trajectory_file, number, "y"),
                      parseNumber(fields[3], trajectory_file, number, "yaw")};
    try
    {
      log.addTrajectoryPose(stamp, 0, pose);
    }
    catch (const std::invalid_argument& error)
    {
      throw InputError(trajectory_file, number, error.what());
    }
  }
  const std::string wifi_file = (fs::path(directory) / Journal::kWifiFile).string();
  std::ifstream wifi(wifi_file);
  if (!wifi) throw InputError(wifi_file, 0, "cannot read the file");
  std::getline(wifi, line);
  WifiScanRecord scan;  // the scan being read: rows of one scan share their stamp
  auto flush = [&]()
  {
    if (!scan.access_points.empty()) log.addScan(scan);
    scan = WifiScanRecord{};
  };
  for (std::size_t number = 2; std::getline(wifi, line); ++number)
  {
    const auto fields = splitQuotedCsv(line);
    if (fields.size() < 5)
      throw InputError(wifi_file, number, "needs stamp,bssid,ssid,frequency,rssi");
    const double stamp = parseNumber(fields[0], wifi_file, number, "stamp");
    if (!scan.access_points.empty() && stamp != scan.stamp) flush();
    scan.stamp = stamp;
    scan.access_points.push_back(
        {fields[1], fields[2],
         static_cast<std::uint32_t>(parseNumber(fields[3], wifi_file, number, "frequency")),
         parseNumber(fields[4], wifi_file, number, "rssi")});
  }
  flush();
  return log;
}

// ---------------------------------------------------------------------------------------------
GridMapperPipeline::GridMapperPipeline(const PipelineOptions& params, const tf2::BufferCore& tf,
                                       Reporter reporter)
    : params_((validate(params), params)),
      tf_(tf),
      log_(std::move(reporter), params.log_throttle_period),
      mapper_(params.slam_config),
      wifi_log_(params.wifi)
{
  if (!params_.journal_directory.empty())
    journal_ = std::make_unique<Journal>(params_.journal_directory);
}

void GridMapperPipeline::addLaserScan(const sensor_msgs::LaserScan& scan)
{
  const double stamp = scan.header.stamp.toSec();
  latest_stamp_ = std::max(latest_stamp_, stamp);
  std::ostringstream where;
  where << std::fixed << std::setprecision(3) << "laser scan at " << stamp << " s (frame '"
        << scan.header.frame_id << "')";
  auto refuse = [&](const std::string& kind, const std::string& why)
  {
    ++counters_.laser_rejected;
    log_.report(Severity::kWarning, kind, stamp,
                "grid_mapper: refused " + where.str() + ": " + why);
  };
  if (scan.header.frame_id.empty()) return refuse("laser.frame", "empty frame_id");
  if (last_laser_stamp_ && stamp <= *last_laser_stamp_)
  {
    std::ostringstream why;
    why << std::fixed << std::setprecision(3) << "not after the previous scan's "
        << *last_laser_stamp_ << " s (time going backwards or a repeated scan)";
    return refuse("laser.time", why.str());
  }
  const LaserScanCheck check = checkLaserScan(geometryOf(scan), scan.ranges);
  if (!check.rejection.empty()) return refuse("laser.ranges", check.rejection);
  if (check.not_finite > 0)
    log_.report(Severity::kInfo, "laser.nan", stamp,
                "grid_mapper: " + where.str() + ": " + std::to_string(check.not_finite) +
                    " NaN/Inf ranges ignored");
  last_laser_stamp_ = stamp;
  queue_.push_back({scan});
}

bool GridMapperPipeline::tfReady(const QueuedScan& queued, std::string* error) const
{
  const ros::Time stamp = queued.scan.header.stamp;
  return tf_.canTransform(params_.odom_frame, params_.base_frame, stamp, error) &&
         tf_.canTransform(params_.base_frame, queued.scan.header.frame_id, stamp, error);
}

SlamStep GridMapperPipeline::process(const QueuedScan& queued)
{
  const ros::Time stamp = queued.scan.header.stamp;
  const auto odom = tf_.lookupTransform(params_.odom_frame, params_.base_frame, stamp);
  const auto sensor = tf_.lookupTransform(params_.base_frame, queued.scan.header.frame_id, stamp);
  const SlamStep step = mapper_.processScan(toMrptScan(queued.scan, sensor.transform),
                                            toPose2D(odom.transform), stamp.toSec());
  ++counters_.laser_processed;
  if (mapper_.keyframeCount() == 0)
  {
    // The map builder refused the scan as its first keyframe: no frame to place poses in yet.
    log_.report(Severity::kWarning, "laser.keyframe", step.stamp,
                "grid_mapper: laser scan at " + std::to_string(step.stamp) +
                    " s gave no keyframe yet (ICP rejected it); its pose is not logged");
    return step;
  }
  if (step.new_keyframe) wifi_log_.setKeyframePose(step.keyframe, step.pose);
  wifi_log_.addTrajectoryPose(step.stamp, step.keyframe, step.pose);
  if (journal_) journal_->append(step);
  return step;
}

std::vector<SlamStep> GridMapperPipeline::processReady()
{
  std::vector<SlamStep> steps;
  while (!queue_.empty())
  {
    const QueuedScan& front = queue_.front();
    std::string error;
    if (tfReady(front, &error))
    {
      steps.push_back(process(front));
      queue_.pop_front();
      continue;
    }
    const double stamp = front.scan.header.stamp.toSec();
    if (*last_laser_stamp_ - stamp <= params_.tf_timeout) break;  // its tf may still come
    ++counters_.laser_rejected;
    ++counters_.laser_tf_dropped;
    std::ostringstream line;
    line << std::fixed << std::setprecision(3) << "grid_mapper: dropped laser scan at " << stamp
         << " s (frame '" << front.scan.header.frame_id << "'): no transform " << params_.odom_frame
         << " <- " << params_.base_frame << " <- " << front.scan.header.frame_id << " within "
         << params_.tf_timeout << " s (check ~odom_frame, ~base_frame and tf): " << error;
    log_.report(Severity::kWarning, "laser.tf", stamp, line.str());
    queue_.pop_front();
  }
  return steps;
}

bool GridMapperPipeline::addWifiScan(const WifiScan& scan)
{
  const double stamp = scan.header.stamp.toSec();
  latest_stamp_ = std::max(latest_stamp_, stamp);
  std::ostringstream where;
  where << std::fixed << std::setprecision(3) << "WiFi scan at " << stamp << " s (frame '"
        << scan.header.frame_id << "')";
  auto refuse = [&](const std::string& kind, const std::string& why)
  {
    ++counters_.wifi_rejected;
    log_.report(Severity::kWarning, kind, stamp,
                "grid_mapper: refused " + where.str() + ": " + why);
    return false;
  };
  const std::string& frame = scan.header.frame_id;
  if (frame.empty()) return refuse("wifi.frame", "empty frame_id (set it to the antenna's frame)");
  // Known to tf: joined to ~base_frame at the latest time (the public question; the scan's own
  // stamp may still be ahead of tf, which the queue waits for).
  if (frame != params_.base_frame &&
      !tf_.canTransform(params_.base_frame, frame, ros::Time(0), nullptr))
    return refuse("wifi.frame", "unknown frame (not ~base_frame and not joined to it in tf)");
  const WifiScanCheck check = checkWifiScan(stamp, toReadings(scan), last_wifi_stamp_);
  if (!check.accepted) return refuse("wifi.scan." + check.kind, check.rejection);
  for (const auto& dropped : check.dropped)
  {
    ++counters_.access_points_dropped;
    log_.report(Severity::kWarning, "wifi.ap", stamp,
                "grid_mapper: " + where.str() + ": left out " + dropped);
  }
  last_wifi_stamp_ = stamp;
  wifi_log_.addScan(*check.accepted);
  if (journal_) journal_->append(*check.accepted);
  ++counters_.wifi_accepted;
  return true;
}

void GridMapperPipeline::refreshKeyframes()
{
  const std::vector<Pose2D> poses = mapper_.keyframePoses();
  for (std::size_t i = 0; i < poses.size(); ++i) wifi_log_.setKeyframePose(i, poses[i]);
}

WifiLog::Snapshot GridMapperPipeline::wifiSnapshot(bool final_pose) const
{
  return wifi_log_.snapshot(params_.map_name, final_pose);
}

WifiMap GridMapperPipeline::wifiMapMsg(const ros::Time& stamp, bool final_pose) const
{
  return toWifiMapMsg(wifiSnapshot(final_pose), wifi_log_, params_.map_frame, stamp);
}

nav_msgs::OccupancyGrid GridMapperPipeline::occupancyGrid(const ros::Time& stamp) const
{
  return toOccupancyGridMsg(mapper_.grid(), params_.map_frame, stamp);
}

std::optional<Pose2D> GridMapperPipeline::mapToOdom() const
{
  if (!mapper_.hasPose()) return std::nullopt;
  return compose(mapper_.currentPose(), inverse(mapper_.currentOdometry()));
}

void GridMapperPipeline::save(const std::string& directory)
{
  namespace fs = std::filesystem;
  refreshKeyframes();
  fs::create_directories(directory);
  writeMapFiles(occupancyGrid(ros::Time(latest_stamp_)), directory, params_.map_name);
  const WifiLog::Snapshot snapshot = wifiSnapshot(true);
  for (const auto& why : snapshot.unplaced)
    log_.report(Severity::kWarning, "wifi.unplaced", latest_stamp_,
                "grid_mapper: WiFi scan left out of wifi.csv: " + why);
  writeGridWifiCsv(snapshot.map, (fs::path(directory) / "wifi.csv").string());

  const fs::path trajectory_tmp = fs::path(directory) / ".trajectory.csv.tmp";
  {
    std::ofstream out(trajectory_tmp);
    out << "stamp,x,y,yaw\n" << std::fixed;
    const auto poses = wifi_log_.trajectory();
    for (std::size_t i = 0; i < poses.size(); ++i)
      out << std::setprecision(6) << wifi_log_.nodes()[i].stamp << "," << poses[i].x << ","
          << poses[i].y << "," << poses[i].yaw << "\n";
    if (!out) throw std::runtime_error("cannot write " + trajectory_tmp.string());
  }
  fs::rename(trajectory_tmp, fs::path(directory) / "trajectory.csv");
}

}  // namespace grid_mapper
}  // namespace wifi_map_merge
