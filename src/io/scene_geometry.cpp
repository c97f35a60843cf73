// Scene loader, part 2: collision geometry of bodies, and the static obstacles.

#include <Eigen/Geometry>
#include <array>
#include <cstdio>
#include <set>

#include <tandem/core/error.hpp>
#include <tandem/geometry/mesh.hpp>
#include <tandem/geometry/octomap.hpp>

#include "io/origin.hpp"
#include "io/scene_parts.hpp"

namespace tandem::io_detail {
namespace {

namespace fs = std::filesystem;

constexpr NumberRule kProbability{0.0, false, "a probability strictly between 0 and 1"};
/// Obstacles in one scene: each is an FCL object checked against every moving body (up to
/// 16 robots x 9 bodies + the object = 145) in every evaluation of the generator, so 1000 make
/// up to 145000 pairs; surroundings denser than that belong in an OctoMap, which is one obstacle.
constexpr size_t kMaxObstacles = 1000;
constexpr std::array<const char*, 5> kShapeKinds = {"box", "cylinder", "capsule", "sphere", "mesh"};

std::string join(const std::vector<std::string>& words, const std::string& separator) {
  std::string text;
  for (const std::string& w : words) text += (text.empty() ? "" : separator) + w;
  return text;
}

/// The one key of `kinds` present in `map`; fails when there are none or several.
std::string pick_kind(YamlReader& map, const std::vector<std::string>& kinds) {
  std::vector<std::string> present;
  for (const std::string& kind : kinds)
    if (map.has(kind)) present.push_back(kind);
  if (present.size() != 1) {
    map.fail("exactly one of the keys " + join(kinds, ", "),
             present.empty() ? "none of them" : join(present, " and "));
  }
  return present.front();
}

Eigen::Vector3d to_vector3(const std::vector<double>& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

std::string format_vector(const Eigen::Vector3d& v) {
  char text[96];
  std::snprintf(text, sizeof text, "[%.6g, %.6g, %.6g]", v.x(), v.y(), v.z());
  return text;
}

Eigen::Vector3d read_mesh_scale(const YamlReader& scale) {
  if (scale.node().IsScalar()) {
    return Eigen::Vector3d::Constant(scale.as_number(kMeshScale));
  }
  if (!scale.node().IsSequence()) scale.fail(std::string(kMeshScale.description) + ", or a list of 3 such numbers");
  return to_vector3(scale.as_numbers(3, kMeshScale));
}

/// Reads the mesh file now, so that a file assimp cannot use, or a mesh that its scale makes
/// absurdly large or small, is refused at its key with the scene file named (issue 9, D1 and
/// D10), not later inside the geometry backend.
void check_mesh(const YamlReader& file, const std::optional<YamlReader>& scale, const GeometrySpec& g) {
  TriangleMesh mesh;
  try {
    mesh = load_mesh(g.mesh_file, g.mesh_scale);
  } catch (const Error& e) {
    file.fail("a mesh file with triangles", "'" + file.as_string() + "' (" + e.what() + ")");
  }
  const MeshBounds bounds = mesh_bounds(mesh);
  const double largest = bounds.size().maxCoeff();
  const double farthest = std::max(bounds.min_G.cwiseAbs().maxCoeff(), bounds.max_G.cwiseAbs().maxCoeff());
  if (largest >= kMinBodySize_m && largest <= kMaxBodySize_m && farthest <= kMaxCoordinate_m) return;
  const YamlReader& at = scale ? *scale : file;
  at.fail("a mesh (scaled) whose largest extent is in [0.0001, 1000] m and whose vertices lie within 100000 m of "
          "its frame",
          describe(at.node()) + " (extents " + format_vector(bounds.size()) + " m)");
}

/// Reads the OctoMap now (as check_mesh does for meshes): readable, an occupancy tree with a
/// resolution in range and at least one occupied voxel in the height band.
void check_octomap(const YamlReader& file, const ObstacleSpec& map) {
  OccupiedVoxels voxels;
  try {
    voxels = load_occupied_voxels(map);
  } catch (const Error& e) {
    file.fail("an OctoMap file with occupied voxels", "'" + file.as_string() + "' (" + e.what() + ")");
  }
  if (!(voxels.resolution_m >= kMinMapResolution_m && voxels.resolution_m <= kMaxMapResolution_m)) {
    file.fail("an OctoMap of resolution 0.001 to 10 m",
              "'" + file.as_string() + "' of resolution " + std::to_string(voxels.resolution_m) + " m");
  }
}

GeometrySpec read_shape(YamlReader& shape, const std::string& kind, const fs::path& base_dir) {
  GeometrySpec g;
  if (kind == "box") {
    g.type = GeometrySpec::Type::kBox;
    g.size_m = to_vector3(shape.required("size_m", "a list of 3 sizes").as_numbers(3, kBodySize));
  } else if (kind == "cylinder" || kind == "capsule") {
    g.type = kind == "cylinder" ? GeometrySpec::Type::kCylinder : GeometrySpec::Type::kCapsule;
    g.radius_m = shape.number("radius_m", kBodySize);
    // A capsule of zero cylindrical length is a sphere; a cylinder needs a length.
    g.length_m = shape.number("length_m", kind == "cylinder" ? kBodySize : kBodySizeOrZero);
  } else if (kind == "sphere") {
    g.type = GeometrySpec::Type::kSphere;
    g.radius_m = shape.number("radius_m", kBodySize);
  } else {
    g.type = GeometrySpec::Type::kMesh;
    const YamlReader file = shape.required("file", "a file path");
    g.mesh_file = resolve_existing_file(file, base_dir);
    const std::optional<YamlReader> scale = shape.optional("scale");
    if (scale) g.mesh_scale = read_mesh_scale(*scale);
    check_mesh(file, scale, g);
  }
  shape.finish();
  return g;
}

}  // namespace

std::string resolve_existing_file(const YamlReader& value, const fs::path& base_dir) {
  const std::string text = value.as_string();
  if (text.empty()) value.fail("a file path");
  const fs::path written(text);
  const fs::path resolved = (written.is_absolute() ? written : base_dir / written).lexically_normal();
  std::error_code error;
  if (!fs::is_regular_file(resolved, error)) {
    value.fail("an existing file", "'" + text + "' (resolved to '" + resolved.string() + "', " +
                                       (fs::exists(resolved, error) ? "not a regular file)" : "which does not exist)"));
  }
  return resolved.string();
}

Eigen::Isometry3d read_origin(YamlReader& origin) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (std::optional<YamlReader> xyz = origin.optional("xyz_m")) X.translation() = to_vector3(xyz->as_numbers(3, kCoordinate));
  if (std::optional<YamlReader> rpy = origin.optional("rpy_rad")) {
    const std::vector<double> a = rpy->as_numbers(3);
    X.linear() = rotation_from_rpy({a[0], a[1], a[2]});
  }
  origin.finish();
  return X;
}

GeometrySpec read_geometry(YamlReader& geometry, const fs::path& base_dir) {
  const std::string kind = pick_kind(geometry, {kShapeKinds.begin(), kShapeKinds.end()});
  YamlReader shape = geometry.map(kind);
  GeometrySpec g = read_shape(shape, kind, base_dir);
  if (std::optional<YamlReader> origin = geometry.optional_map("origin")) g.X_BG = read_origin(*origin);
  if (std::optional<YamlReader> proxy = geometry.optional("proxy")) {
    if (g.type != GeometrySpec::Type::kMesh && g.type != GeometrySpec::Type::kCylinder)
      proxy->fail("no proxy: only a mesh or a cylinder takes one (a " + kind + " is its own proxy)");
    g.proxy = proxy->as_choice<GeometrySpec::Proxy>({{"box", GeometrySpec::Proxy::kBox}, {"sphere", GeometrySpec::Proxy::kSphere}});
  }
  geometry.finish();
  return g;
}

std::vector<ObstacleSpec> read_obstacles(YamlReader& root, const fs::path& base_dir) {
  std::vector<ObstacleSpec> obstacles;
  const std::optional<YamlReader> list = root.optional("obstacles");
  if (!list) return obstacles;
  std::set<std::string> names;
  std::vector<std::string> kinds(kShapeKinds.begin(), kShapeKinds.end());
  kinds.push_back("octomap");
  for (YamlReader entry : list->as_list(0, kMaxObstacles)) {
    ObstacleSpec o;
    o.name = read_name(entry, "name");
    if (!names.insert(o.name).second) entry.required("name", "").fail("a name not used by another obstacle");
    const std::string kind = pick_kind(entry, kinds);
    YamlReader shape = entry.map(kind);
    Eigen::Isometry3d X_W = Eigen::Isometry3d::Identity();
    if (std::optional<YamlReader> origin = entry.optional_map("origin")) X_W = read_origin(*origin);
    if (kind == "octomap") {
      o.type = ObstacleSpec::Type::kOctomap;
      const YamlReader file = shape.required("file", "a file path (.bt or .ot)");
      const std::string extension = fs::path(file.as_string()).extension().string();
      if (extension != ".bt" && extension != ".ot") file.fail("an OctoMap file ending in .bt or .ot");
      o.octomap_file = resolve_existing_file(file, base_dir);
      if (std::optional<YamlReader> threshold = shape.optional("occupancy_threshold")) {
        o.occupancy_threshold = threshold->as_number(kProbability);
        if (o.occupancy_threshold >= 1.0) threshold->fail(kProbability.description);
      }
      if (std::optional<YamlReader> band = shape.optional("z_range_m")) {
        const std::vector<double> z = band->as_numbers(2);
        if (!(z[0] <= z[1])) band->fail("[lo, hi] with lo <= hi (the heights kept, map frame)");
        o.occupancy_min_z_m = z[0];
        o.occupancy_max_z_m = z[1];
      }
      shape.finish();
      o.X_WM = X_W;
      check_octomap(file, o);
    } else {
      o.type = ObstacleSpec::Type::kGeometry;
      o.geometry = read_shape(shape, kind, base_dir);
      o.geometry.X_BG = X_W;
    }
    entry.finish();
    obstacles.push_back(std::move(o));
  }
  return obstacles;
}

}  // namespace tandem::io_detail
