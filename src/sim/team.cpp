#include "wifi_map_merge/sim/team.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "wifi_map_merge/sim/grid_team.h"
#include "wifi_map_merge/sim/rng.h"

namespace wifi_map_merge
{
namespace sim
{
namespace
{
constexpr double kAliasingMinDistance = 8.0;  // false edges join places at least this far apart

void validate(const TeamOptions& o)
{
  const auto require = [](bool ok, const std::string& what)
  {
    if (!ok) throw std::invalid_argument("simulated team: " + what);
  };
  require(o.grid_scans >= 1, "grid-scans must be >= 1");
  require(o.vertices >= 1, "vertices must be >= 1");
  require(o.access_points >= 1, "aps must be >= 1");
  require(o.missed_probability >= 0.0 && o.missed_probability < 1.0, "missed must be in [0, 1)");
  require(o.inside_radius > 0.0, "inside-radius must be > 0");
  require(o.speed > 0.0 && o.scan_rate_hz > 0.0 && o.vertex_spacing > 0.0,
          "speed, scan rate and vertex spacing must be > 0");
  require(o.edge_radius > 0.0, "edge radius must be > 0");
  require(std::isnan(o.camera_card_offset_db) || std::abs(o.camera_card_offset_db) <= 30.0,
          "card-offset-db must be within +-30 dB");
  require(o.grid_coverage > 0.0 && o.grid_coverage <= 1.0, "grid-coverage must be in (0, 1]");
  require(o.grid_robots == 0 || (o.grid_robots >= 2 && o.grid_robots <= 4),
          "grid-robots must be 2..4");
  require(o.grid_overlap >= 0.0 && o.grid_overlap <= 0.9, "grid-overlap must be in [0, 0.9]");
  require(o.grid_robots == 0 || o.grid_coverage >= 1.0,
          "grid-coverage and grid-robots do not go together (the team's logs are whole)");
}

MapFrame drawFrame(const std::string& map, bool random, Rng& rng)
{
  MapFrame frame;
  frame.map = map;
  // Draw even for identity frames, so --frames does not change anything else of a seed.
  const double theta = rng.uniform(-M_PI, M_PI);
  const Eigen::Vector2d t(rng.uniform(-20.0, 20.0), rng.uniform(-20.0, 20.0));
  if (random)
  {
    frame.theta = theta;
    frame.translation = t;
  }
  return frame;
}

/// A plausible number of image features shared by two camera views: many when close and
/// facing the same way, fewer with distance and with the angle between the views.
double sharedFeatures(double distance, double heading_difference, Rng& rng)
{
  const double facing = 0.35 + 0.65 * 0.5 * (1.0 + std::cos(heading_difference));
  return std::round(20.0 + 280.0 * std::exp(-distance / 0.8) * facing * rng.uniform(0.85, 1.15));
}

std::vector<AppearanceEdge> appearanceEdges(const World& world, const RobotRun& camera,
                                            const TeamOptions& o, Rng& rng)
{
  std::vector<AppearanceEdge> edges;
  std::set<std::pair<VertexId, VertexId>> joined;
  std::vector<std::pair<VertexId, VertexId>> look_alike;
  const std::size_t n = camera.samples.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
    {
      const Pose2& a = camera.samples[i];
      const Pose2& b = camera.samples[j];
      const double distance = (a.position - b.position).norm();
      if (distance <= o.edge_radius && world.lineOfSight(a.position, b.position))
      {
        edges.push_back({i, j, sharedFeatures(distance, b.heading - a.heading, rng)});
        joined.insert({i, j});
      }
      else if (distance >= kAliasingMinDistance &&
               world.lookAlikeClass(a.position) == world.lookAlikeClass(b.position))
        look_alike.push_back({i, j});
    }
  // Perceptual aliasing: a few false edges between distant places that look alike.
  for (std::size_t k = 0; k < o.aliasing_edges && !look_alike.empty(); ++k)
  {
    const std::size_t pick = rng.index(look_alike.size());
    const auto [i, j] = look_alike[pick];
    look_alike[pick] = look_alike.back();
    look_alike.pop_back();
    if (joined.insert({i, j}).second) edges.push_back({i, j, std::round(rng.uniform(20.0, 80.0))});
  }
  return edges;
}

RobotRun driveRobot(const std::string& name, bool camera, const Card& card, const Polyline& route,
                    std::size_t samples, double period, const TeamOptions& o, Rng& path_rng)
{
  const double length = (static_cast<double>(samples) - 1.0) * period * o.speed + 1e-3;
  RobotRun run{name, camera, card, lapPath(route, length, o.lap_jitter, path_rng)};
  run.speed = o.speed;
  run.start_stamp = o.start_stamp;
  for (std::size_t i = 0; i < samples; ++i)
  {
    run.stamps.push_back(o.start_stamp + static_cast<double>(i) * period);
    run.samples.push_back(run.poseAt(run.stamps.back()));
  }
  return run;
}

/// The routes of a team with chosen overlap, each robot driven with its own generator (filled
/// into `rngs`, so the final drive repeats the plan's scans exactly).
std::vector<RobotRoute> gridTeamRoutes(const World& world, const TeamOptions& o, Rng& path_rng,
                                       std::vector<Rng>& rngs)
{
  Rng team_rng = path_rng.fork(8);
  for (int r = 0; r < o.grid_robots; ++r)
    rngs.push_back(team_rng.fork(static_cast<std::uint64_t>(r)));
  const DriveScans drive = [&](std::size_t robot, const Polyline& route)
  {
    Rng rng = rngs[robot];
    const RobotRun run = driveRobot(gridTeamMapName(robot), false, Card{"grid", 0.0}, route,
                                    o.grid_scans, 1.0 / o.scan_rate_hz, o, rng);
    std::vector<Eigen::Vector2d> positions;
    for (const Pose2& pose : run.samples) positions.push_back(pose.position);
    return positions;
  };
  const GridTeamPlan plan =
      planGridTeam(world, o.grid_robots, o.grid_overlap, o.grid_overlap_radius, drive);
  std::vector<RobotRoute> routes;
  for (std::size_t r = 0; r < plan.routes.size(); ++r)
    routes.push_back({gridTeamMapName(r), plan.routes[r]});
  return routes;
}

std::vector<GridOverlapTruth> measuredOverlaps(const SimulatedDataset& data, double radius)
{
  std::vector<GridOverlapTruth> overlaps;
  for (auto a = data.grid_truth.begin(); a != data.grid_truth.end(); ++a)
    for (auto b = std::next(a); b != data.grid_truth.end(); ++b)
    {
      std::vector<Eigen::Vector2d> pa, pb;
      for (const GridPoseTruth& p : a->second) pa.push_back(p.world);
      for (const GridPoseTruth& p : b->second) pb.push_back(p.world);
      overlaps.push_back({a->first, b->first, scanOverlap(pa, pb, radius)});
    }
  return overlaps;
}

void scanAlong(const RadioModel& radio, RobotRun& run, Rng& rng)
{
  for (const Pose2& pose : run.samples)
    run.scans.push_back(radio.scanAccessPoints(pose.position, run.card, rng));
}

std::string formatRow(const char* format, double a, double b, double c, double d)
{
  char line[160];
  std::snprintf(line, sizeof line, format, a, b, c, d);
  return line;
}

void writeText(const std::filesystem::path& path, const std::string& text)
{
  std::ofstream out(path, std::ios::trunc);
  out << text;
  if (!out.flush()) throw std::runtime_error(path.string() + ": cannot write");
}

/// Drops the grid scans beyond a cut across the camera route's longer side that leaves
/// `coverage` of the camera's samples within `radius` of the logs on the kept side, and the
/// grid maps left empty.
void restrictGridCoverage(SimulatedDataset& data, const RobotRun& camera, double coverage,
                          double radius, Rng& rng)
{
  if (coverage >= 1.0 || camera.samples.empty()) return;
  Eigen::Vector2d low = camera.samples.front().position, high = low;
  for (const Pose2& pose : camera.samples)
  {
    low = low.cwiseMin(pose.position);
    high = high.cwiseMax(pose.position);
  }
  const int axis = (high - low).x() >= (high - low).y() ? 0 : 1;
  const bool keep_low = rng.bernoulli(0.5);
  // The cut is the nearest to the kept end among the grid scans' own coordinates (at 2 %
  // steps) whose kept scans still cover `coverage` of the camera samples the whole logs cover.
  std::vector<double> along;
  for (const auto& [map, poses] : data.grid_truth)
    for (const GridPoseTruth& p : poses) along.push_back(p.world[axis]);
  if (along.empty()) return;
  std::sort(along.begin(), along.end());
  if (!keep_low) std::reverse(along.begin(), along.end());
  const auto coveredBy = [&](double cut)
  {
    std::size_t covered = 0;
    for (const Pose2& pose : camera.samples)
    {
      bool near = false;
      for (const auto& [map, poses] : data.grid_truth)
        for (std::size_t i = 0; i < poses.size() && !near; ++i)
          near = (keep_low ? poses[i].world[axis] <= cut : poses[i].world[axis] >= cut) &&
                 (poses[i].world - pose.position).norm() <= radius;
      covered += near;
    }
    return covered;
  };
  const double wanted = coverage * static_cast<double>(coveredBy(along.back()));
  double cut = along.back();
  for (int step = 1; step <= 50; ++step)
  {
    const double candidate = along[static_cast<std::size_t>(step * (along.size() - 1) / 50)];
    if (static_cast<double>(coveredBy(candidate)) >= wanted)
    {
      cut = candidate;
      break;
    }
  }
  const auto beyond = [&](const Eigen::Vector2d& world)
  { return keep_low ? world[axis] > cut : world[axis] < cut; };
  std::vector<GridWifiMap> kept_maps;
  std::vector<MapFrame> kept_frames;
  for (std::size_t m = 0; m < data.dataset.grid_maps.size(); ++m)
  {
    GridWifiMap& map = data.dataset.grid_maps[m];
    std::vector<GridPoseTruth>& truth = data.grid_truth[map.name];
    std::vector<GridScan> scans;
    std::vector<GridPoseTruth> poses;
    for (std::size_t i = 0; i < truth.size(); ++i)
      if (!beyond(truth[i].world))
      {
        scans.push_back(map.scans[i]);
        poses.push_back(truth[i]);
      }
    if (scans.empty())
    {
      data.grid_truth.erase(map.name);
      continue;
    }
    map.scans = std::move(scans);
    truth = std::move(poses);
    kept_maps.push_back(std::move(map));
    kept_frames.push_back(data.frames[m]);
  }
  data.dataset.grid_maps = std::move(kept_maps);
  data.frames = std::move(kept_frames);
}

}  // namespace

Eigen::Vector2d MapFrame::toMap(const Eigen::Vector2d& world) const
{
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * world.x() - s * world.y() + translation.x(),
          s * world.x() + c * world.y() + translation.y()};
}

Eigen::Vector2d MapFrame::toWorld(const Eigen::Vector2d& map_point) const
{
  const Eigen::Vector2d d = map_point - translation;
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
}

std::vector<TruthVertex> labelVertices(const SimulatedDataset& data, const std::string& appearance,
                                       const std::vector<VertexId>& ids,
                                       const std::vector<Eigen::Vector2d>& world_positions,
                                       double radius)
{
  World walls;
  walls.walls = data.walls;
  std::vector<TruthVertex> truth;
  for (std::size_t i = 0; i < ids.size(); ++i)
  {
    TruthVertex t;
    t.appearance_map = appearance;
    t.id = ids[i];
    t.world = world_positions[i];
    double nearest = radius;
    for (const MapFrame& frame : data.frames)
    {
      const auto poses = data.grid_truth.find(frame.map);
      if (poses == data.grid_truth.end()) continue;
      for (const GridPoseTruth& pose : poses->second)
      {
        const double distance = (pose.world - t.world).norm();
        if (distance <= nearest && walls.lineOfSight(pose.world, t.world))
        {
          nearest = distance;
          t.grid_map = frame.map;
          t.position = frame.toMap(t.world);
        }
      }
    }
    truth.push_back(t);
  }
  return truth;
}

SimulatedTeam simulateTeam(const TeamOptions& o)
{
  validate(o);
  const World world = makeWorld(o.world);
  Rng root(o.seed);
  RadioOptions params;
  params.access_points = o.access_points;
  params.missed_probability = o.missed_probability;
  SimulatedTeam team{world, RadioModel(world, params, root.fork(1).next()), {}, {}};
  Rng frame_rng = root.fork(2), path_rng = root.fork(3), scan_rng = root.fork(4);
  Rng edge_rng = root.fork(5), card_rng = root.fork(6);

  const double drawn_offset = (card_rng.bernoulli(0.5) ? 1.0 : -1.0) * card_rng.uniform(2.0, 4.0);
  const double camera_offset =
      std::isnan(o.camera_card_offset_db) ? drawn_offset : o.camera_card_offset_db;

  SimulatedDataset& data = team.data;
  std::vector<Rng> team_rngs;  // empty: the world's routes, driven with path_rng
  const std::vector<RobotRoute> routes =
      o.grid_robots > 0 ? gridTeamRoutes(world, o, path_rng, team_rngs) : world.grid_routes;
  for (std::size_t r = 0; r < routes.size(); ++r)
  {
    const RobotRoute& route = routes[r];
    Rng team_rng = team_rngs.empty() ? Rng(0) : team_rngs[r];
    RobotRun run =
        driveRobot(route.map, false, Card{"grid_" + route.map, 0.0}, route.waypoints, o.grid_scans,
                   1.0 / o.scan_rate_hz, o, team_rngs.empty() ? path_rng : team_rng);
    scanAlong(team.radio, run, scan_rng);
    run.frame = drawFrame(route.map, o.random_frames, frame_rng);
    GridWifiMap map;
    map.name = route.map;
    std::vector<GridPoseTruth>& truth = data.grid_truth[route.map];
    for (std::size_t i = 0; i < run.samples.size(); ++i)
    {
      const Eigen::Vector2d in_map = run.frame.toMap(run.samples[i].position);
      map.scans.push_back({run.stamps[i], in_map, team.radio.toReadings(run.scans[i])});
      truth.push_back({run.stamps[i], in_map, run.samples[i].position});
    }
    data.dataset.grid_maps.push_back(std::move(map));
    data.frames.push_back(run.frame);
    team.robots.push_back(std::move(run));
  }

  RobotRun camera = driveRobot("cam", true, Card{"camera", camera_offset}, world.camera_route,
                               o.vertices, o.vertex_spacing / o.speed, o, path_rng);
  scanAlong(team.radio, camera, scan_rng);
  AppearanceMap appearance;
  appearance.name = camera.name;
  std::vector<VertexId> ids;
  std::vector<Eigen::Vector2d> positions;
  for (std::size_t i = 0; i < camera.samples.size(); ++i)
  {
    appearance.vertices.push_back({i, camera.stamps[i], team.radio.toReadings(camera.scans[i])});
    ids.push_back(i);
    positions.push_back(camera.samples[i].position);
  }
  appearance.edges = appearanceEdges(world, camera, o, edge_rng);
  data.dataset.appearance_maps.push_back(std::move(appearance));
  Rng coverage_rng = root.fork(7);
  restrictGridCoverage(data, camera, o.grid_coverage, o.inside_radius, coverage_rng);
  if (o.grid_robots > 0) data.grid_overlaps = measuredOverlaps(data, o.grid_overlap_radius);
  if (o.truth_sees_walls) data.walls = world.walls;
  data.truth = labelVertices(data, camera.name, ids, positions, o.inside_radius);
  team.robots.push_back(std::move(camera));
  return team;
}

void writeSimulatedDataset(const SimulatedDataset& data, const std::string& directory)
{
  namespace fs = std::filesystem;
  writeDataset(data.dataset, directory);
  writeTruth(data.truth, directory);
  const fs::path truth = fs::path(directory) / "truth";
  fs::create_directories(truth);
  for (const auto& [map, poses] : data.grid_truth)
  {
    std::ostringstream out;
    out << "stamp,x,y,world_x,world_y\n";
    for (const GridPoseTruth& p : poses)
      out << formatRow("%.3f,%.3f,%.3f,%.3f", p.stamp, p.map_position.x(), p.map_position.y(),
                       p.world.x())
          << formatRow(",%.3f\n", p.world.y(), 0, 0, 0);
    writeText(truth / ("grid_" + map + ".csv"), out.str());
  }
  std::ostringstream frames;
  frames << "map,tx,ty,theta\n";
  for (const MapFrame& f : data.frames)
    frames << f.map
           << formatRow(",%.4f,%.4f,%.6f\n", f.translation.x(), f.translation.y(), f.theta, 0);
  writeText(truth / "frames.csv", frames.str());
  if (!data.grid_overlaps.empty())
  {
    std::ostringstream overlaps;
    overlaps << "map,other,overlap,common_area\n";
    for (const GridOverlapTruth& g : data.grid_overlaps)
      overlaps << g.map << "," << g.other << formatRow(",%.4f,", g.overlap, 0, 0, 0)
               << (std::isnan(g.common_area) ? "" : formatRow("%.4f", g.common_area, 0, 0, 0))
               << "\n";
    writeText(truth / "grid_overlap.csv", overlaps.str());
  }
  if (data.walls.empty()) return;
  std::ostringstream walls;
  walls << "x0,y0,x1,y1\n";
  for (const Wall& w : data.walls)
    walls << formatRow("%.4f,%.4f,%.4f,%.4f\n", w.a.x(), w.a.y(), w.b.x(), w.b.y());
  writeText(truth / "walls.csv", walls.str());
}

std::vector<SurveyLocation> surveyLocations(const RadioModel& radio, const Card& card,
                                            std::size_t count,
                                            std::size_t observations_per_location, Rng& rng)
{
  std::vector<SurveyLocation> locations;
  for (const Eigen::Vector2d& p : spacedPoints(radio.world().survey_routes, count))
  {
    SurveyLocation location;
    location.position = p;
    for (std::size_t k = 0; k < observations_per_location; ++k)
      location.observations.push_back(radio.scan(p, card, rng));
    locations.push_back(std::move(location));
  }
  return locations;
}

std::vector<SurveyLocation> surveyLocations(const std::string& world, std::size_t count,
                                            std::size_t observations_per_location,
                                            std::uint64_t seed)
{
  Rng root(seed);
  const RadioModel radio(makeWorld(world), RadioOptions{}, root.fork(1).next());
  Rng scan_rng = root.fork(4);
  return surveyLocations(radio, Card{"survey", 0.0}, count, observations_per_location, scan_rng);
}

}  // namespace sim
}  // namespace wifi_map_merge
