// The exploration loop's settings (paper section II): the map, the bounds, how often to scan,
// when to stop, and the policies that keep the loop from looping (giving up a frontier that
// no pose reached clears, the view on the way to a target).
#pragma once

#include <Eigen/Geometry>

#include "harmex/map/occupancy_map.hpp"

namespace harmex::explore {

struct ExplorerParams {
  map::MapParams map;               ///< resolution_m comes from the world
  Eigen::AlignedBox3d bounds;       ///< the part to explore; cells outside are walls
  double scan_spacing_m = 0.5;      ///< take a scan every this much path
  int max_scans = 3000;             ///< stop with `max_scans` after this many scans
  double time_limit_s = 0.0;        ///< stop with `time_limit` after this long (0: none)
  bool mode_2d = false;             ///< explore the horizontal plane of the start (Eq. 7)
  double robot_radius_m = 0.0;      ///< obstacles inflated by this for motion (0: a point)
  int max_arrivals_per_target = 5;  ///< arrivals at a frontier that stays one before it is
                                    ///< given up (marked unreachable)
  double give_up_radius_m = 1.0;    ///< giving up a target gives up the frontier cells
                                    ///< connected to it within this distance
  /// A course that ends in its target frontier cell (harmonic, nearest-frontier) may stop
  /// this far (straight line) short of the cell's unknown side and look at it from there,
  /// instead of from inside the cell, a tenth of a cell from the unseen surface. Halved after
  /// each arrival that left the cell a frontier, so a cell that is only visible from close by
  /// is still reached. 0 (the paper: the streamline's end, looking into the unknown): with
  /// look_at_target the camera already sees the target on the way, and a standoff took more
  /// scans, measured on paper_room (harmonic): 78 scans at 0, 90 at 1 m, 97 at 1.5 m, 127
  /// at 2 m (the path 35.7, 36.1, 28.9 and 31.4 m).
  double view_standoff_m = 0.0;
  /// On the way to a course's target the camera looks at the target's unknown side at every
  /// scan where that lies within the camera's range and the known free space gives a line
  /// of sight to the target cell, and along the path elsewhere. A scan along the path sees
  /// mostly what the last one saw; one at the target may clear it early (the course then
  /// ends). Measured with the harmonic planner: paper_room 78 scans and 35.7 m against 231
  /// and 108.6 m looking along the path, paper_room_51 713 and 351.7 m against 1033 and
  /// 506.4 m. Every planner's courses follow the same rule.
  bool look_at_target = true;
  double relocate_radius_m = 0.6;  ///< an estimated pose that drifted into a wall or unknown
                                   ///< cell of the map plans from the nearest free cell
                                   ///< within this distance (0: never)
  /// Plan (and, for the harmonic planner, solve) at every scan, also while the course is
  /// still good and will be kept. Off: a scan on a good course makes no plan (counted in
  /// ExplorationResult::plans_skipped): the plan would be thrown away. On reproduces the
  /// loop that planned at every scan (its planning ops and the warm starts it gave).
  bool plan_on_course = false;
  /// Keep a field snapshot at scans 1, K + 1, 2K + 1, ... that plan (0: none); a scan on a
  /// kept course solves no field, so it has none (see plan_on_course).
  int snapshot_every = 0;
  /// Keep, per scan, the cells that turned occupied or stopped being occupied and the
  /// frontier cells that appeared or went (ExplorationResult::recording, the run folder's
  /// scans.bin that `harmex view` replays). Changes no result: it reads the map (OctoMap's
  /// change detection lists the leaves each scan changed) and the planning grid's frontier.
  /// Cost, measured: recording took 0.13 s of a 59 s run on paper_room_51 (762 scans) and
  /// 0.10 s of 47 s on geb079 (1792 scans), under 0.3 %, plus a hash-map entry per changed
  /// leaf inside Integrate (on and off runs differ by less than their noise); 12 bytes of
  /// memory per changed cell; scans.bin 13 kB (paper_room), 123 kB and 130 kB.
  bool record_scans = true;
  void validate() const;
};

}  // namespace harmex::explore
