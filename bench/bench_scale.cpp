// Loading and planning at survey scale: the AHN3 Delft crop tiled T x T (made here, in the build
// folder, from $TORRT_DATA_DIR/ahn3_delft_merged.ply; never committed), then
//   * torrt_plan from start to written outputs (a plan, and --analyze-only), and
//   * what a user would write with PCL instead: pcl::io::loadPLYFile + KdTreeFLANN,
// each in its own child process, timed by wall clock with the file written to disk and in the page
// cache, and its peak resident memory (ru_maxrss, mapped pages included) per point. Each runs
// once to warm up and then --repeat times in a row (3 by default), torrt into an empty output
// folder, and the median wall time and the largest peak are printed. Results and the command line are in
// docs/benchmarks.md ("Survey scale").
//
//   bench_scale [--tiles 1,4] [--repeat 3] [--torrt-plan PATH] [--keep]
#include <pcl/io/ply_io.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Cloud {
  std::vector<float> xyz;  // as in the file (local x, y; absolute z)
  std::string offset_comment;
  float min_x = 1e30f, max_x = -1e30f, min_y = 1e30f, max_y = -1e30f;
};

/// The shared AHN3 PLY: binary little endian, float x y z, ushort intensity, uchar classification.
Cloud readAhn(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  Cloud c;
  std::string line;
  std::size_t n = 0;
  std::vector<std::string> props;
  while (std::getline(in, line)) {
    if (line.rfind("comment offset_xyz", 0) == 0) c.offset_comment = line;
    if (line.rfind("element vertex ", 0) == 0) n = std::stoul(line.substr(15));
    if (line.rfind("property ", 0) == 0) props.push_back(line);
    if (line == "end_header") break;
  }
  if (props.size() != 5 || props[0] != "property float x" || props[3] != "property ushort intensity")
    throw std::runtime_error(path + ": not the expected AHN3 layout");
  const std::size_t stride = 15;
  std::vector<char> body(n * stride);
  in.read(body.data(), static_cast<std::streamsize>(body.size()));
  if (static_cast<std::size_t>(in.gcount()) != body.size()) throw std::runtime_error(path + ": truncated");
  c.xyz.resize(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    std::memcpy(&c.xyz[3 * i], &body[i * stride], 12);
    c.min_x = std::min(c.min_x, c.xyz[3 * i]), c.max_x = std::max(c.max_x, c.xyz[3 * i]);
    c.min_y = std::min(c.min_y, c.xyz[3 * i + 1]), c.max_y = std::max(c.max_y, c.xyz[3 * i + 1]);
  }
  return c;
}

/// T x T copies side by side, float x y z only (12 bytes per point).
std::size_t writeTiled(const Cloud& c, int tiles, const std::string& path) {
  const float w = c.max_x - c.min_x, h = c.max_y - c.min_y;
  const std::size_t n = c.xyz.size() / 3;
  std::ofstream out(path, std::ios::binary);
  out << "ply\nformat binary_little_endian 1.0\ncomment AHN3 Delft crop tiled " << tiles << " x " << tiles
      << " (benchmark data)\n"
      << c.offset_comment << "\nelement vertex " << n * tiles * tiles
      << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  std::vector<float> buf(c.xyz.size());
  for (int j = 0; j < tiles; ++j)
    for (int i = 0; i < tiles; ++i) {
      for (std::size_t k = 0; k < n; ++k) {
        buf[3 * k] = c.xyz[3 * k] + static_cast<float>(i) * w;
        buf[3 * k + 1] = c.xyz[3 * k + 1] + static_cast<float>(j) * h;
        buf[3 * k + 2] = c.xyz[3 * k + 2];
      }
      out.write(reinterpret_cast<const char*>(buf.data()), static_cast<std::streamsize>(buf.size() * sizeof(float)));
    }
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path);
  // On disk before any run is timed: no write-back of the file while a run reads it.
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0 || ::fsync(fd) != 0) throw std::runtime_error("cannot sync " + path);
  ::close(fd);
  return n * tiles * tiles;
}

struct Run {
  double wall_s = 0.0;
  long max_rss_kb = 0;
  int code = -1;
};

/// The median wall time and the largest peak of several runs; a failed run's exit code wins.
Run summary(std::vector<Run> runs) {
  for (const Run& r : runs)
    if (r.code != 0) return r;
  std::sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) { return a.wall_s < b.wall_s; });
  Run m = runs[runs.size() / 2];
  for (const Run& r : runs) m.max_rss_kb = std::max(m.max_rss_kb, r.max_rss_kb);
  return m;
}

/// Runs `argv` (or, with argv empty, `fn`) in a child; wall time and peak RSS of the child.
template <class Fn>
Run inChild(const std::vector<std::string>& argv, Fn fn) {
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    if (argv.empty()) _exit(fn());
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    const int devnull = ::open("/dev/null", O_WRONLY);
    if (devnull >= 0) dup2(devnull, 1);
    execv(a[0], a.data());
    _exit(127);
  }
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  Run r;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.max_rss_kb = ru.ru_maxrss;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

int pclBaseline(const std::string& path) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  if (pcl::io::loadPLYFile(path, *cloud) != 0) return 3;
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);
  std::vector<int> idx(1);
  std::vector<float> d(1);
  return tree.nearestKSearch(cloud->points[0], 1, idx, d) == 1 ? 0 : 4;
}

void warm(const std::string& path) {  // page cache
  std::ifstream in(path, std::ios::binary);
  std::vector<char> b(1 << 20);
  while (in.read(b.data(), static_cast<std::streamsize>(b.size())) || in.gcount() > 0) {
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> tiles = {1, 4};
  std::string plan = "apps/torrt_plan";
  bool keep = false;
  int repeat = 3;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--tiles" && i + 1 < argc) {
      tiles.clear();
      std::stringstream ss(argv[++i]);
      for (std::string t; std::getline(ss, t, ',');) tiles.push_back(std::stoi(t));
    } else if (a == "--torrt-plan" && i + 1 < argc) {
      plan = argv[++i];
    } else if (a == "--repeat" && i + 1 < argc) {
      repeat = std::atoi(argv[++i]);
      if (repeat < 1 || repeat > 100) {
        std::cerr << "bench_scale: --repeat " << argv[i] << " is not in [1, 100]\n";
        return 2;
      }
    } else if (a == "--keep") {
      keep = true;
    } else {
      std::cerr << "usage: bench_scale [--tiles 1,4] [--repeat 3] [--torrt-plan PATH] [--keep]\n";
      return 2;
    }
  }
  const char* env = std::getenv("TORRT_DATA_DIR");
  const std::string data = env ? env : TORRT_DATA_DIR_DEFAULT;
  const std::string src = data + "/ahn3_delft_merged.ply";
  if (!fs::exists(src)) {
    std::cerr << "bench_scale: " << src << " not found (set TORRT_DATA_DIR)\n";
    return 2;
  }
  if (!fs::exists(plan)) {
    std::cerr << "bench_scale: " << plan << " not found (run from the build folder or give --torrt-plan)\n";
    return 2;
  }
  const Cloud c = readAhn(src);
  fs::create_directories("bench_scale_data");
  std::printf("%-6s %11s %9s | %-30s | %-30s | %-30s | %s\n", "tiles", "points", "file MB",
              "torrt_plan plan: s, pts/s, B/pt", "torrt_plan --analyze-only", "PCL loadPLYFile + KdTreeFLANN",
              "PCL / plan");
  for (const int t : tiles) {
    const std::string file = "bench_scale_data/ahn3_x" + std::to_string(t) + ".ply";
    const std::size_t n = writeTiled(c, t, file);
    warm(file);
    // The AHN3 low-altitude query of the flight-safety tests, in the first tile.
    const std::vector<std::string> plan_args = {plan,
                                                "--map",
                                                file,
                                                "--start",
                                                "190.8,91.3,12.89",
                                                "--goal",
                                                "78.8,224.3,7.89",
                                                "--seed",
                                                "5",
                                                "--step-size",
                                                "5",
                                                "--safe-dist",
                                                "3",
                                                "--ceiling",
                                                "13.394",
                                                "--quiet",
                                                "--out",
                                                "bench_scale_data/out"};
    std::vector<std::string> an_args = {
        plan, "--map", file, "--analyze-only", "--quiet", "--out", "bench_scale_data/an"};
    // Each command runs once to warm up (its result dropped), then --repeat times in a row; each
    // torrt run writes into an empty folder, with nothing of the run before still being written
    // back to disk.
    const auto runs = [&](const std::vector<std::string>& args, const std::string& out_dir, auto fn) {
      std::vector<Run> rs;
      for (int r = 0; r <= repeat; ++r) {
        if (!out_dir.empty()) fs::remove_all(out_dir);
        ::sync();
        const Run one = inChild(args, fn);
        if (r > 0) rs.push_back(one);
      }
      return rs;
    };
    const std::vector<Run> ps = runs(plan_args, "bench_scale_data/out", [] { return 0; });
    const std::vector<Run> as = runs(an_args, "bench_scale_data/an", [] { return 0; });
    const std::vector<Run> bs = runs({}, "", [&] { return pclBaseline(file); });
    const Run p = summary(ps), a = summary(as), b = summary(bs);
    const auto cell = [n](const Run& r) {
      char buf[96];
      if (r.code != 0)
        std::snprintf(buf, sizeof buf, "exit %d after %.2f s", r.code, r.wall_s);
      else
        std::snprintf(buf, sizeof buf, "%6.2f s %6.2f M/s %6.1f B", r.wall_s, n / r.wall_s / 1e6,
                      r.max_rss_kb * 1024.0 / static_cast<double>(n));
      return std::string(buf);
    };
    char ratio[32] = "-";
    if (p.code == 0 && b.code == 0) std::snprintf(ratio, sizeof ratio, "%.1fx", b.wall_s / p.wall_s);
    std::printf("%-6d %11zu %9.1f | %-30s | %-30s | %-30s | %s\n", t, n, fs::file_size(file) / 1e6, cell(p).c_str(),
                cell(a).c_str(), cell(b).c_str(), ratio);
    std::fflush(stdout);
    if (!keep) fs::remove(file);
  }
  return 0;
}
