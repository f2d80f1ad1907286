// Merger's results: the placements, the per-map overlap summaries and evidence, the models.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "merger_state.h"
#include "wifi_map_merge/core/merger.h"

namespace wifi_map_merge
{
std::vector<VertexPlacement> Merger::placements() const
{
  std::vector<VertexPlacement> result;
  std::size_t count = 0;  // read once a merge over every vertex: no regrowth of the result
  for (const auto& [name, state] : appearance_) count += state->vertices.size();
  result.reserve(count);
  for (const auto& [name, state] : appearance_)
    for (std::size_t v = 0; v < state->vertices.size(); ++v)
    {
      VertexPlacement& p = result.emplace_back();
      p.appearance_map = name;
      p.id = state->ids[v];
      p.overlap_confidence = state->confidence[v];
      const int label = state->label[v];
      if (label >= 0 && static_cast<std::size_t>(label) < grid_models_.size())
      {
        p.grid_map = grid_models_[static_cast<std::size_t>(label)]->name();
        p.position = state->placement[v].position;
        p.position_sigma = state->placement[v].sigma;
      }
    }
  return result;
}

std::vector<OverlapSummary> Merger::overlapSummaries() const
{
  std::vector<OverlapSummary> summaries;
  for (const auto& [name, state] : appearance_)
  {
    OverlapSummary s;
    s.appearance_map = name;
    s.vertices = state->vertices.size();
    for (const auto& model : grid_models_) s.vertices_in[model->name()] = 0;
    double confidence = 0.0;
    for (std::size_t v = 0; v < state->vertices.size(); ++v)
    {
      const int label = state->label[v];
      if (label >= 0 && static_cast<std::size_t>(label) < grid_models_.size())
        ++s.vertices_in[grid_models_[static_cast<std::size_t>(label)]->name()];
      else
        ++s.vertices_outside;
      confidence += state->confidence[v];
    }
    for (std::size_t m = 0; m < state->offsets.size() && m < grid_models_.size(); ++m)
      s.card_offset_db[grid_models_[m]->name()] = state->offsets[m];
    for (std::size_t m = 0; m < state->distance_weights.size() && m < grid_models_.size(); ++m)
      s.distance_weight[grid_models_[m]->name()] = state->distance_weights[m];
    for (std::size_t m = 0; m < state->new_access_points.size() && m < grid_models_.size(); ++m)
      s.new_access_points[grid_models_[m]->name()] = state->new_access_points[m].size();
    for (std::size_t m = 0; m < state->local_access_points.size() && m < grid_models_.size(); ++m)
      s.unheard_rule[grid_models_[m]->name()] = state->local_access_points[m] != 0;
    const double shift = options_.overlap.heard_shift;
    for (std::size_t v = 0; v < state->vertices.size(); ++v)
    {
      const int label = state->label[v];
      if (label < 0 || static_cast<std::size_t>(label) >= grid_models_.size()) continue;
      const auto m = static_cast<std::size_t>(label);
      if (m < state->local_access_points.size() && state->local_access_points[m] &&
          state->evidence[v][m].margin - shift <= 0.0)
        ++s.inside_by_shift[grid_models_[m]->name()];
    }
    s.mean_confidence = s.vertices ? confidence / static_cast<double>(s.vertices) : 0.0;
    summaries.push_back(s);
  }
  return summaries;
}

std::vector<std::string> OverlapSummary::restingOnTheShift() const
{
  std::vector<std::string> maps;
  for (const auto& [grid, by_shift] : inside_by_shift)
  {
    const auto in = vertices_in.find(grid);
    if (in != vertices_in.end() && in->second > 0 &&
        static_cast<double>(by_shift) > kShiftAloneAbove * static_cast<double>(in->second))
      maps.push_back(grid);
  }
  return maps;
}

std::string OverlapSummary::verdict() const
{
  if (tooFewToDecide()) return "too few vertices to decide";
  char accuracy[48];
  std::snprintf(accuracy, sizeof accuracy, "expected accuracy %.2f", mean_confidence);
  std::string why = accuracy;
  for (const std::string& grid : restingOnTheShift())
    why += "; the unheard rule alone puts " + std::to_string(inside_by_shift.at(grid)) + " of " +
           std::to_string(vertices_in.at(grid)) + " inside '" + grid + "'";
  return uncertain() ? "uncertain (" + why + ")" : why;
}

std::vector<EvidenceRow> Merger::evidenceRows() const
{
  std::vector<EvidenceRow> rows;
  for (const auto& [name, state] : appearance_)
    for (std::size_t v = 0; v < state->vertices.size(); ++v)
      for (std::size_t m = 0; m < state->evidence[v].size() && m < grid_models_.size(); ++m)
      {
        if (!state->evidence[v][m].evaluated || grid_models_[m]->usesClassifier()) continue;
        EvidenceRow row;
        row.appearance_map = name;
        row.id = state->ids[v];
        row.grid_map = grid_models_[m]->name();
        row.parts = state->evidence[v][m].parts.clipped();
        row.margin = state->evidence[v][m].margin;
        row.offset_db = m < state->offsets.size() ? state->offsets[m] : 0.0;
        row.gap = state->gap[v];
        row.label = state->label[v] >= 0
                        ? grid_models_[static_cast<std::size_t>(state->label[v])]->name()
                        : "";
        rows.push_back(row);
      }
  return rows;
}

std::vector<std::string> Merger::gridMapNames() const
{
  std::vector<std::string> names;
  for (const auto& model : grid_models_) names.push_back(model->name());
  return names;
}

std::shared_ptr<const GridModel> Merger::gridModel(const std::string& name) const
{
  for (const auto& model : grid_models_)
    if (model->name() == name) return model;
  return nullptr;
}

}  // namespace wifi_map_merge
