// torrt_plan on survey data: the corridor crop (brute force: a plan on the cropped map reports the
// clearance the whole map gives its path), tiles from repeated --map or a directory or config
// lines, units and the map.* frame fields, class requests, and the flags' one-line errors.
#include "support/data.hpp"
#include "support/process.hpp"
#include "support/scene_files.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using P = torrt::test::ScenePoint;
std::vector<P> scene() { return torrt::test::pillarWallScene(); }
std::string xyz(const std::vector<P>& pts, double metres_per_unit = 1.0) {
  return torrt::test::sceneXyz(pts, metres_per_unit, 4);
}
std::vector<P> pathCsv(const std::string& file) { return torrt::test::csvPoints(file, 0); }
double clearance(const std::vector<P>& path, const std::vector<P>& pts) {
  return torrt::test::bruteSegmentClearance(path, pts);
}
std::string lastErrorLine(const std::string& err) { return torrt::test::lastErrorLine(err, "torrt_plan"); }

using torrt::test::slurp;

torrt::test::CommandResult plan(const std::string& args) {
  return torrt::test::runCommand(torrt::test::torrtPlanCommand(args));
}

void write(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

/// The number after `"key": ` at its first occurrence after `after`.
double jsonNumber(const std::string& json, const std::string& key, const std::string& after = "") {
  std::size_t from = after.empty() ? 0 : json.find("\"" + after + "\"");
  EXPECT_NE(from, std::string::npos) << after;
  const std::size_t at = json.find("\"" + key + "\": ", from);
  EXPECT_NE(at, std::string::npos) << key;
  std::size_t v = at + key.size() + 4;
  if (json[v] == '[') ++v;  // an array: its first number
  return std::stod(json.substr(v));
}

class SurveyPlan : public ::testing::Test {
 protected:
  std::string dir = torrt::test::tempDir("survey_plan");
  std::vector<P> pts = scene();
  std::string map = dir + "/scene.xyz";
  void SetUp() override { write(map, xyz(pts)); }
};

TEST_F(SurveyPlan, CroppedPlanReportsTheClearanceOfTheWholeMap) {
  // The corridor: start and goal near y = 15, the crop 8 m around them keeps y in [7, 23] only.
  // The start is 1.3 m over the floor, so the path's clearance is below S + one cell, the range
  // where a cropped map's clearance is exact.
  const std::string common = " --map-kind full3d --start 5,15,1.3 --goal 55,15,4 --step-size 2 --safe-dist 1.2 --quiet";
  const auto whole = plan("--map '" + map + "'" + common + " --out '" + dir + "/whole'");
  ASSERT_EQ(whole.code, 0) << whole.err;
  const auto cropped = plan("--map '" + map + "'" + common + " --crop-margin 8 --out '" + dir + "/crop'");
  ASSERT_EQ(cropped.code, 0) << cropped.err;
  const std::string j = slurp(dir + "/crop/plan.json");
  EXPECT_LT(jsonNumber(j, "points"), 0.7 * double(pts.size()));  // the crop dropped points
  EXPECT_NE(j.find("\"crop\""), std::string::npos);
  const double keep = jsonNumber(j, "keep_beyond_planning_box_m");
  EXPECT_NEAR(keep, 1.2 + 0.15, 1e-12);  // S + one height cell (S / 8)
  const std::vector<P> path = pathCsv(dir + "/crop/path.csv");
  ASSERT_GE(path.size(), 2u);
  const double reported = jsonNumber(j, "min_clearance_m", "result");
  const double truth = clearance(path, pts);  // against every point of the file, cropped or not
  EXPECT_GE(reported, 1.2);
  EXPECT_LT(reported, keep);           // within the exact range of a cropped map's clearance
  EXPECT_NEAR(reported, truth, 2e-4);  // path.csv rounds to 0.1 mm
  // The path stays inside the planning box: S + one cell inside the crop.
  for (const P& p : path) {
    EXPECT_GE(p.y, 15 - 8 + keep - 1e-3);
    EXPECT_LE(p.y, 15 + 8 - keep + 1e-3);
  }
  // A start closer to the crop's edge than S + one cell: a one-line usage error.
  const auto narrow = plan("--map '" + map + "'" + common + " --crop 4.5,0,60,30 --out '" + dir + "/narrow'");
  EXPECT_EQ(narrow.code, 2);
  EXPECT_NE(lastErrorLine(narrow.err).find("within S + one height cell (1.350 m) of the crop's edge"),
            std::string::npos)
      << narrow.err;
  // An explicit box, and a path high over the floor: a clearance above S + one cell is exact
  // against the loaded points; against the whole file it is at least S + one cell.
  const auto box = plan("--map '" + map +
                        "' --map-kind full3d --start 5,15,6 --goal 55,15,6 --step-size 2 --safe-dist 1.2 "
                        "--quiet --crop 0,5,60,25 --out '" +
                        dir + "/box'");
  ASSERT_EQ(box.code, 0) << box.err;
  const double box_reported = jsonNumber(slurp(dir + "/box/plan.json"), "min_clearance_m", "result");
  const double box_truth = clearance(pathCsv(dir + "/box/path.csv"), pts);
  EXPECT_LE(box_truth, box_reported + 2e-4);
  EXPECT_GE(box_truth, std::min(box_reported, keep) - 2e-4);
}

TEST_F(SurveyPlan, TilesFromRepeatedMapADirectoryOrConfigLinesAreOneMap) {
  fs::create_directories(dir + "/tiles");
  std::vector<P> west, east;
  for (const P& p : pts) (p.x < 30 ? west : east).push_back(p);
  write(dir + "/tiles/w.xyz", xyz(west));
  write(dir + "/tiles/e.xyz", xyz(east));
  const std::string q = " --analyze-only --quiet";
  const auto one = plan("--map '" + map + "'" + q + " --out '" + dir + "/one'");
  const auto two =
      plan("--map '" + dir + "/tiles/w.xyz' --map '" + dir + "/tiles/e.xyz'" + q + " --out '" + dir + "/two'");
  const auto d = plan("--map '" + dir + "/tiles'" + q + " --out '" + dir + "/dir'");
  write(dir + "/c.yaml",
        "map: " + dir + "/tiles/w.xyz\nmap: " + dir + "/tiles/e.xyz\nanalyze-only: true\nquiet: true\n");
  const auto cfg = plan("--config '" + dir + "/c.yaml' --out '" + dir + "/cfg'");
  for (const auto* r : {&one, &two, &d, &cfg}) ASSERT_EQ(r->code, 0) << r->err;
  const double n = jsonNumber(slurp(dir + "/one/analysis.json"), "points");
  EXPECT_EQ(n, double(pts.size()));
  for (const char* o : {"two", "dir", "cfg"}) {
    const std::string j = slurp(dir + "/" + o + "/analysis.json");
    EXPECT_EQ(jsonNumber(j, "points"), n) << o;
    EXPECT_NE(j.find("\"files\""), std::string::npos) << o;
    EXPECT_EQ(jsonNumber(j, "step_size_m"), jsonNumber(slurp(dir + "/one/analysis.json"), "step_size_m")) << o;
  }
  // --map stays single-valued for the other flags.
  const auto twice = plan("--map '" + map + "' --quiet --analyze-only --units ft --units m --out '" + dir + "/x'");
  EXPECT_EQ(twice.code, 2);
  EXPECT_NE(lastErrorLine(twice.err).find("--units given twice"), std::string::npos) << twice.err;
}

TEST_F(SurveyPlan, UnitsScaleTheMapAndPlanJsonRecordsTheFrame) {
  const std::string ft = dir + "/scene_ft.xyz";
  write(ft, xyz(pts, 0.3048));  // the same scene in international feet
  const auto r = plan("--map '" + ft + "' --units ft --analyze-only --quiet --out '" + dir + "/ft'");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string j = slurp(dir + "/ft/analysis.json");
  EXPECT_EQ(jsonNumber(j, "unit_to_m"), 0.3048);
  EXPECT_EQ(jsonNumber(j, "vertical_unit_to_m"), 0.3048);
  EXPECT_NE(j.find("\"crs\": null"), std::string::npos);
  EXPECT_NEAR(jsonNumber(j, "max_m", "bounds"), 60.0, 1e-3);  // metres, not feet
  // Every format records the frame, the embedded map too.
  const auto e = plan("--analyze-only --quiet --out '" + dir + "/emb'");
  ASSERT_EQ(e.code, 0) << e.err;
  const std::string ej = slurp(dir + "/emb/analysis.json");
  EXPECT_EQ(jsonNumber(ej, "unit_to_m"), 1.0);
  EXPECT_NE(ej.find("\"crs\": null"), std::string::npos);
}

TEST_F(SurveyPlan, BadSurveyFlagsAreOneLineErrors) {
  const std::string m = " --map '" + map + "' --analyze-only --quiet --out '" + dir + "/bad'";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--units yard", "--units: 'yard' is not m, ft, us-ft"},
      {"--vertical-units -2", "--vertical-units: '-2'"},
      {"--classes 2,300", "--classes: '300' in '2,300' is not a class code"},
      {"--classes none", "--classes: 'none' would keep no point"},
      {"--crop 1,2,3", "--crop: '1,2,3' is not X0,Y0,X1,Y1"},
      {"--crop 5,0,1,9", "is not X0,Y0,X1,Y1 with X0 < X1"},
      {"--crop-margin 5", "--crop-margin: needs --start and --goal"},
      {"--crop-margin -1 --start 1,1,1 --goal 2,2,2", "--crop-margin: '-1' must be > 0 m"},
  };
  for (const auto& [flags, needle] : cases) {
    const auto r = plan(flags + m);
    EXPECT_EQ(r.code, 2) << flags << ": " << r.err;
    EXPECT_NE(lastErrorLine(r.err).find(needle), std::string::npos) << flags << ": " << r.err;
  }
  // A class request on a file without classes names the file (exit 3, a file problem).
  const auto c = plan("--drop-classes 7" + m);
  EXPECT_EQ(c.code, 3) << c.err;
  EXPECT_NE(lastErrorLine(c.err).find("scene.xyz: a class filter was requested, but xyz files carry no classification"),
            std::string::npos)
      << c.err;
  const auto emb = plan("--units ft --analyze-only --quiet --out '" + dir + "/e2'");
  EXPECT_EQ(emb.code, 2);
  EXPECT_NE(lastErrorLine(emb.err).find("--units: applies to a --map file"), std::string::npos) << emb.err;
  // No progress line: stderr is not a terminal here.
  const auto ok = plan("--map '" + map + "' --analyze-only --quiet --out '" + dir + "/ok'");
  EXPECT_EQ(ok.err.find("reading map"), std::string::npos) << ok.err;
}

}  // namespace

TEST_F(SurveyPlan, AnalyzeOnlyWithACropNeedsNoStartOrGoal) {
  const auto r = plan("--map '" + map + "' --crop 20,5,40,25 --analyze-only --quiet --out '" + dir + "/an'");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string j = slurp(dir + "/an/analysis.json");
  EXPECT_NE(j.find("\"crop_dropped\""), std::string::npos);
  // The C-space's x range is the crop shrunk by S + one cell.
  const double keep = jsonNumber(j, "keep_beyond_planning_box_m");
  EXPECT_NEAR(jsonNumber(j, "planning_box_m"), 20 + keep, 1e-9);
}

// A geo-referenced mission keeps S + its margin (position uncertainty + acceptance radius + the
// transform's accuracy): a crop must hold every point within that clearance of the planning box,
// not only those within S. The scene in RD New coordinates; the pillar wall at x = 30..31 lies
// outside a crop that ends at x = 29.5. A goal 2 m from the wall is within S + one cell of no
// loaded point's absence, yet short of the mission's clearance: it must be refused, and every run
// that exits 0 must keep the required clearance from every point of the whole file (brute force).
TEST_F(SurveyPlan, ACropHoldsTheMissionMarginNotOnlyS) {
  const double ox = 84808.0, oy = 447412.0;
  std::vector<P> rd = pts;
  for (P& p : rd) p.x += ox, p.y += oy;
  const std::string rd_map = dir + "/rd.xyz";
  write(rd_map, xyz(rd));
  char ends[160];
  const auto run = [&](double goal_x, const std::string& crop, const std::string& name) {
    std::snprintf(ends, sizeof ends, " --start %.1f,%.1f,5 --goal %.1f,%.1f,5", ox + 5, oy + 15, ox + goal_x, oy + 8);
    return plan("--map '" + rd_map +
                "' --crs EPSG:28992 --map-kind full3d --step-size 2 --safe-dist 1.2 "
                "--position-uncertainty 1 --acceptance-radius 0.5 --ceiling 14 --quiet" +
                std::string(ends) + crop + " --out '" + dir + "/" + name + "'");
  };
  char crop[128];
  std::snprintf(crop, sizeof crop, " --crop %.1f,%.1f,%.1f,%.1f", ox - 1, oy - 1, ox + 29.5, oy + 31);
  // The goal 2 m from the wall: without a crop it is refused as too close to the map ...
  const auto whole = run(28.0, "", "whole");
  EXPECT_EQ(whole.code, 2) << whole.err;
  // ... and with the crop too: 28 m is within the mission's clearance + one cell of the crop's edge.
  const auto cropped = run(28.0, crop, "cropped");
  EXPECT_EQ(cropped.code, 2) << cropped.err;
  EXPECT_NE(lastErrorLine(cropped.err).find("within the required clearance (S 1.200 m + margin"), std::string::npos)
      << cropped.err;
  EXPECT_FALSE(fs::exists(dir + "/cropped/path.csv"));
  // A goal 6 m from the wall plans on the crop, and its legs keep the required clearance from the
  // whole file, the wall included.
  const auto far = run(24.0, crop, "far");
  ASSERT_EQ(far.code, 0) << far.err;
  const std::string j = slurp(dir + "/far/plan.json");
  const double required = jsonNumber(j, "required_clearance_m", "mission");
  EXPECT_GE(required, 1.2 + 1.5);
  EXPECT_NEAR(jsonNumber(j, "required_clearance_m", "crop"), required, 1e-9);
  EXPECT_GE(jsonNumber(j, "keep_beyond_planning_box_m"), required);
  const std::vector<P> path = pathCsv(dir + "/far/path.csv");
  ASSERT_GE(path.size(), 2u);
  EXPECT_GE(clearance(path, rd), required - 2e-4);  // path.csv rounds to 0.1 mm
  EXPECT_LE(path.back().x, ox + 29.5 - jsonNumber(j, "keep_beyond_planning_box_m") + 1e-3);
}

// A tile that is missing from a tile set is unknown space, not free: an 80 x 80 m ground in four
// 40 m quadrant tiles, a 20 m block 15 m tall in the north-east one, and that tile left out. The
// straight line from the north-west to the south-east quadrant crosses the block. The plan on
// the three tiles must keep S from the missing quadrant, so its path keeps S from every point of
// the complete scan (brute force over all four tiles); a goal inside the hole is refused; and
// --holes free plans there as the user says.
TEST_F(SurveyPlan, AMissingTileIsUnknownSpaceNotFree) {
  std::vector<P> all;
  for (double x = 0; x <= 80; x += 0.5)
    for (double y = 0; y <= 80; y += 0.5) {
      const bool block = x >= 50 && x <= 70 && y >= 50 && y <= 70;
      all.push_back({x, y, block ? 15.0 : 0.0});
      if (block && (x == 50 || x == 70 || y == 50 || y == 70))
        for (double z = 0; z < 15; z += 0.5) all.push_back({x, y, z});
    }
  fs::create_directories(dir + "/tiles3");
  std::vector<P> q[4];
  for (const P& p : all) q[(p.x < 40 ? 0 : 1) + (p.y < 40 ? 0 : 2)].push_back(p);
  // Quadrant index: +1 for x >= 40, +2 for y >= 40. So 0: SW, 1: SE, 2: NW, 3: NE (the block).
  write(dir + "/tiles3/sw.xyz", xyz(q[0]));
  write(dir + "/tiles3/se.xyz", xyz(q[1]));
  write(dir + "/tiles3/nw.xyz", xyz(q[2]));
  const std::string common = " --start 30,75,8 --goal 75,30,8 --safe-dist 3 --step-size 5 --ceiling 30";
  const auto r = plan("--map '" + dir + "/tiles3'" + common + " --quiet --out '" + dir + "/three'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: the map has"), std::string::npos) << r.err;
  const std::string j = slurp(dir + "/three/plan.json");
  EXPECT_GE(jsonNumber(j, "hole_area_m2"), 0.9 * 40 * 40);
  const std::vector<P> path = pathCsv(dir + "/three/path.csv");
  ASSERT_GE(path.size(), 2u);
  EXPECT_GE(clearance(path, all), 3.0 - 2e-4);  // against the complete scan, the missing tile included
  // Every segment stays S from the missing quadrant (x, y >= 40), sampled every 0.5 % of it.
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    for (int k = 0; k <= 200; ++k) {
      const double t = k / 200.0;
      const double x = path[i].x + t * (path[i + 1].x - path[i].x), y = path[i].y + t * (path[i + 1].y - path[i].y);
      EXPECT_GE(std::hypot(std::max(0.0, 40 - x), std::max(0.0, 40 - y)), 3.0 - 1e-3)
          << "segment " << i << " at " << x << "," << y;
    }
  // A goal in the missing tile: a one-line error naming the hole, and no files.
  const auto in_hole = plan("--map '" + dir +
                            "/tiles3' --start 30,75,8 --goal 60,60,8 --safe-dist 3 --step-size 5 "
                            "--ceiling 30 --quiet --out '" +
                            dir + "/in_hole'");
  EXPECT_EQ(in_hole.code, 2) << in_hole.err;
  EXPECT_NE(lastErrorLine(in_hole.err).find("--goal 60,60,8 is inside an unscanned area of the map (hole"),
            std::string::npos)
      << in_hole.err;
  EXPECT_FALSE(fs::exists(dir + "/in_hole/plan.json"));
  // A mission's start in the hole: the hole is named (before home, which has no ground there).
  const auto mission = plan("--map '" + dir +
                            "/tiles3' --map-offset 85000,447000,0 --crs EPSG:28992 --start "
                            "85060,447060,8 --goal 85030,447075,8 --safe-dist 3 --step-size 5 --ceiling 30 --quiet "
                            "--out '" +
                            dir + "/mission'");
  EXPECT_EQ(mission.code, 2) << mission.err;
  EXPECT_NE(lastErrorLine(mission.err).find("--start 85060,447060,8 is inside an unscanned area of the map (hole"),
            std::string::npos)
      << mission.err;
  EXPECT_EQ(mission.err.find("note:"), std::string::npos) << mission.err;
  // --holes free: the user says the area is open; plan.json records it.
  const auto free_run = plan("--map '" + dir +
                             "/tiles3' --start 30,75,8 --goal 60,60,8 --safe-dist 3 --step-size 5 "
                             "--ceiling 30 --holes free --quiet --out '" +
                             dir + "/free'");
  ASSERT_EQ(free_run.code, 0) << free_run.err;
  EXPECT_NE(slurp(dir + "/free/plan.json").find("\"holes\": \"free\""), std::string::npos);
  // The complete scan has no hole.
  fs::create_directories(dir + "/tiles4");
  for (int k = 0; k < 4; ++k) write(dir + "/tiles4/t" + std::to_string(k) + ".xyz", xyz(q[k]));
  const auto four = plan("--map '" + dir + "/tiles4' --analyze-only --quiet --out '" + dir + "/four'");
  ASSERT_EQ(four.code, 0) << four.err;
  EXPECT_EQ(jsonNumber(slurp(dir + "/four/analysis.json"), "hole_area_m2"), 0.0);
}
