#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "app/command_options.h"
#include "app/commands.h"
#include "superz/base/check.h"
#include "superz/geometry/mesh.h"
#include "superz/geometry/volume_io.h"

namespace superz {
namespace {

constexpr const char* kDescription =
    R"(A volume (.inr, .inr.gz, .nii, .nii.gz, .nrrd, .seg.nrrd, .raw with .raw.json): dimensions,
spacing, origin, voxel type, then either each label with its voxel count (an integer volume of
at most 128 distinct values, or any .seg.nrrd: a segmentation) or, for intensities, the value range, mean,
percentiles and a histogram. --labels or --intensities chooses. A mesh (.obj, .off, .stl, .ply):
vertices, faces, bounds and manifoldness.)";

// More distinct values than this in an integer volume: intensities (a CT, an MRI), not labels.
// Segmentations hold fewer (TotalSegmentator's 117 classes with the background).
constexpr std::size_t kMaxLabels = 128;

bool IsSegmentationFile(const std::filesystem::path& p) {
  std::string name = p.filename().string();
  for (char& c : name) c = char(std::tolower(c));
  return name.size() > 9 && name.compare(name.size() - 9, 9, ".seg.nrrd") == 0;
}

bool IsMeshFile(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  for (char& c : ext) c = char(std::tolower(c));
  return ext == ".obj" || ext == ".off" || ext == ".stl" || ext == ".ply";
}

void PrintMesh(const std::filesystem::path& path) {
  const Mesh mesh = LoadMesh(path);
  const MeshTopology topology = AnalyseTopology(mesh);
  const Eigen::AlignedBox3f b = mesh.Bounds();
  std::printf("file: %s\ntype: mesh\nvertices: %zu\nfaces: %zu\n", path.c_str(),
              mesh.num_vertices(), mesh.num_triangles());
  std::printf("bounds: [%g, %g, %g] to [%g, %g, %g] mm\n", b.min().x(), b.min().y(), b.min().z(),
              b.max().x(), b.max().y(), b.max().z());
  std::printf("manifold: %s\nclosed: %s\nboundary_edges: %d\n", topology.manifold ? "yes" : "no",
              topology.closed ? "yes" : "no", topology.boundary_edges);
}

// Range, mean, percentiles (nearest rank) and a 16-bin histogram of a volume's values.
void PrintIntensities(const ScalarVolume& volume) {
  std::vector<float> v = volume.values();
  if (v.empty()) {
    std::printf("intensities: none (no voxels)\n");
    return;
  }
  const auto [lo, hi] = volume.Range();
  double sum = 0;
  for (const float x : v) sum += x;
  std::printf("intensities: %zu voxels\n  range: %g to %g\n  mean: %g\n  percentiles:", v.size(),
              lo, hi, sum / double(v.size()));
  for (const double q : {1.0, 5.0, 25.0, 50.0, 75.0, 95.0, 99.0}) {
    const std::size_t rank = std::min(v.size() - 1, std::size_t(q / 100.0 * double(v.size())));
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(rank), v.end());
    std::printf(" p%g %g%s", q, v[rank], q < 99.0 ? "," : "\n");
  }
  constexpr int kBins = 16, kBar = 40;
  std::vector<std::size_t> bins(kBins, 0);
  const double width = hi > lo ? (double(hi) - double(lo)) / kBins : 1.0;
  for (const float x : v) ++bins[std::min(kBins - 1, int((double(x) - double(lo)) / width))];
  const std::size_t most = *std::max_element(bins.begin(), bins.end());
  std::printf("  histogram (%d bins of %g):\n", kBins, width);
  for (int b = 0; b < kBins; ++b) {
    const int bar = int(double(kBar) * double(bins[b]) / double(most) + 0.5);
    std::printf("    [%10.4g, %10.4g) %10zu %s\n", double(lo) + b * width,
                double(lo) + (b + 1) * width, bins[b], std::string(std::size_t(bar), '#').c_str());
  }
}

void PrintVolume(const std::filesystem::path& path, bool labels_wanted, bool intensities_wanted) {
  const VolumeFileInfo info = ReadVolumeInfo(path);
  const GridGeometry& g = info.geometry;
  std::printf("file: %s\nformat: %s\ntype: %s\n", path.c_str(), info.format.c_str(),
              info.data_type.c_str());
  std::printf("dimensions: %d x %d x %d\n", g.dims.x(), g.dims.y(), g.dims.z());
  const Eigen::Vector3d origin = g.origin.array() + 0.0;  // a file's −0 prints as 0
  std::printf("spacing: %g %g %g mm\norigin: %g %g %g mm\n", g.spacing.x(), g.spacing.y(),
              g.spacing.z(), origin.x(), origin.y(), origin.z());
  // RAS, as 3D Slicer shows it: columns are the world directions of the i, j, k axes.
  std::printf("direction (RAS; columns: i, j, k axes): %s\n", MatrixText(g.direction).c_str());
  const Eigen::AlignedBox3d box = g.Bounds();
  const Eigen::Vector3d lo = box.min().array() + 0.0, hi = box.max().array() + 0.0;
  std::printf("world bounds (RAS): [%g, %g] x [%g, %g] x [%g, %g] mm\n", lo.x(), hi.x(), lo.y(),
              hi.y(), lo.z(), hi.z());
  if (!info.segments.empty()) {
    std::printf("segments: %zu\n", info.segments.size());
    for (const VolumeSegment& s : info.segments) {
      std::printf("  label %u: %s", unsigned(s.label),
                  s.name.empty() ? "(no name)" : s.name.c_str());
      if (s.color) std::printf(", colour %g %g %g", s.color->x(), s.color->y(), s.color->z());
      std::printf("\n");
    }
  }
  const bool integer = info.data_type.find("int") != std::string::npos;
  if (integer && !intensities_wanted) {
    try {
      const LabelVolume labels = LoadLabelVolume(path);
      const std::map<std::uint16_t, std::size_t> counts = labels.LabelCounts();
      if (labels_wanted || counts.size() <= kMaxLabels || IsSegmentationFile(path)) {
        std::printf("labels:\n");
        for (const auto& [label, count] : counts)
          std::printf("  %u: %zu voxels\n", unsigned(label), count);
        return;
      }
      std::printf("%zu distinct values: read as intensities (--labels lists them)\n",
                  counts.size());
    } catch (const InputError&) {
      if (labels_wanted) throw;
      // Not usable as labels (e.g. negative values): report it as intensities.
    }
  }
  if (labels_wanted && !integer)
    throw InputError(path.string() + ": --labels: the voxels are " + info.data_type +
                     ", not integers");
  PrintIntensities(LoadScalarVolume(path));
}

}  // namespace

int InfoCommand(const Args& args) {
  CommandOptions cli("info", kDescription);
  std::string file;
  bool labels = false, intensities = false;
  cli.AddPositional("FILE", file, "a volume or mesh file");
  cli.AddSwitch("--labels", labels, "list an integer volume's values as labels");
  cli.AddSwitch("--intensities", intensities,
                "give an integer volume's value range, percentiles and histogram");
  if (const auto status = cli.Parse(args)) return *status;
  if (labels && intensities) throw InputError("--labels and --intensities: give at most one");
  const std::filesystem::path path = file;
  if (IsMeshFile(path))
    PrintMesh(path);
  else
    PrintVolume(path, labels, intensities);
  return 0;
}

}  // namespace superz
