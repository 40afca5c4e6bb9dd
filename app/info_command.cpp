#include <cstdio>
#include <filesystem>

#include "app/command_line.h"
#include "app/commands.h"
#include "superz/base/check.h"
#include "superz/geometry/mesh.h"
#include "superz/geometry/volume_io.h"

namespace superz {
namespace {

constexpr const char* kUsage = R"(usage: superz info FILE

A volume (.inr, .inr.gz, .nii, .nii.gz, .nrrd, .seg.nrrd, .raw with .raw.json): dimensions,
spacing, origin, voxel type, and for integer volumes each label with its voxel count; for others
the value range. A mesh (.obj, .off, .stl, .ply): vertices, faces, bounds and manifoldness.
)";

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

void PrintVolume(const std::filesystem::path& path) {
  const VolumeFileInfo info = ReadVolumeInfo(path);
  const GridGeometry& g = info.geometry;
  std::printf("file: %s\nformat: %s\ntype: %s\n", path.c_str(), info.format.c_str(),
              info.data_type.c_str());
  std::printf("dimensions: %d x %d x %d\n", g.dims.x(), g.dims.y(), g.dims.z());
  std::printf("spacing: %g %g %g mm\norigin: %g %g %g mm\n", g.spacing.x(), g.spacing.y(),
              g.spacing.z(), g.origin.x(), g.origin.y(), g.origin.z());
  const bool integer = info.data_type.find("int") != std::string::npos;
  if (integer) {
    try {
      const LabelVolume labels = LoadLabelVolume(path);
      std::printf("labels:\n");
      for (const auto& [label, count] : labels.LabelCounts())
        std::printf("  %u: %zu voxels\n", unsigned(label), count);
      return;
    } catch (const InputError&) {
      // Not usable as labels (e.g. negative values): report it as intensities.
    }
  }
  const ScalarVolume values = LoadScalarVolume(path);
  const auto [lo, hi] = values.Range();
  std::printf("range: %g to %g\n", lo, hi);
}

}  // namespace

int InfoCommand(const Args& args) {
  if (WantsHelp(args, kUsage)) return 0;
  const CommandLine cl(args, {}, {});
  if (cl.positionals().size() != 1) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const std::filesystem::path path = cl.positionals()[0];
  if (IsMeshFile(path))
    PrintMesh(path);
  else
    PrintVolume(path);
  return 0;
}

}  // namespace superz
