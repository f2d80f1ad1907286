// wmm_merger_bench --extend (merger_bench_extend.cpp).
#pragma once

#include <cstddef>

#include "wifi_map_merge/core/dataset_io.h"

/// A core Merger holds every grid map (the first one trained without its last `added` scans)
/// and every appearance map, merged; then those scans are added by GridModel::extend and the
/// merge that follows is timed, beside a full retrain of the whole log and the column re-read
/// it costs. The extended merge is compared with the retrained one.
int extendBench(const wifi_map_merge::Dataset& dataset, std::size_t added, std::size_t repeat);
