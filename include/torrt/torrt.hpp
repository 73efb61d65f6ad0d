#pragma once
// Umbrella header: the whole public API of libtorrt.
#include "torrt/analysis/map_analysis.hpp"
#include "torrt/collision/collision_checker.hpp"
#include "torrt/core/error.hpp"
#include "torrt/core/rng.hpp"
#include "torrt/core/types.hpp"
#include "torrt/io/files.hpp"
#include "torrt/io/json.hpp"
#include "torrt/io/map_io.hpp"
#include "torrt/map/point_cloud_map.hpp"
#include "torrt/map/scene_generator.hpp"
#include "torrt/planner/planner.hpp"
#include "torrt/planner/target_rrt.hpp"
