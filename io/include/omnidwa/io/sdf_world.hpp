#pragma once
// Gazebo worlds: an SDFormat file (read by Debian's libsdformat 12) turned into placed meshes
// and shapes, one per <collision> of every model, at the pose its nesting gives it
// (world -> model -> nested model -> link -> collision, with relative_to and <include> poses
// resolved by sdformat's pose graph). libsdformat stays out of this header.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "omnidwa/io/mesh_entry.hpp"

namespace omnidwa::io {

//! An SDF world could not be read or turned into geometry. what() is "<file>: <problem>".
class SdfWorldError : public std::runtime_error {
 public:
  SdfWorldError(const std::filesystem::path& file, const std::string& problem)
      : std::runtime_error(file.string() + ": " + problem) {}
};

struct SdfWorldOptions {
  //! Folders searched, in order, for `model://NAME/...` (each holds NAME/model.config or
  //! NAME/model.sdf), before the environment's.
  std::vector<std::filesystem::path> model_paths;
  //! Also search $GAZEBO_MODEL_PATH, $GZ_SIM_RESOURCE_PATH and $IGN_GAZEBO_RESOURCE_PATH
  //! (colon-separated), after model_paths.
  bool use_environment = true;
  //! Top-level (or scoped nested, "a::b") model names whose collisions go to `unknown`
  //! instead of `known`: the same world serves tests of unknown obstacles.
  std::vector<std::string> unknown_models;
  //! Models left out entirely (the vehicle itself, a heightmap, a model with no collisions).
  std::vector<std::string> skip_models;
  //! A <plane> collides everywhere in Gazebo (its <size> only sizes the visual): it becomes a
  //! square of this side [m] centred on the plane's origin.
  double plane_size_m = 20.0;
  //! What a non-static model becomes (Gazebo would simulate it; omnidwa keeps it where its
  //! pose puts it): Known (default), Unknown or Skip.
  enum class NonStatic { Known, Unknown, Skip };
  NonStatic non_static = NonStatic::Known;
  //! The world to read when the file has several; empty: the first.
  std::string world_name;
  //! Segments around a cylinder's axis (circumscribed polygon: the shape contains the cylinder).
  int cylinder_segments = 24;

  std::vector<std::string> validate() const;
};

struct SdfWorld {
  std::string world_name;
  std::vector<MeshEntry> known;    //!< every collision of known models, in file order
  std::vector<MeshEntry> unknown;  //!< those of unknown_models (and non-static ones when Unknown)
  std::vector<std::string> models; //!< every model's scoped name, in file order (nested: "a::b")
  std::vector<std::filesystem::path> search_path;  //!< where model:// was looked for
};

//! Reads `file` (an .sdf or .world). Mesh URIs: model://NAME/rest (search path), file://ABS,
//! absolute, or relative to the SDF file that names them. Errors (SdfWorldError): the file
//! cannot be parsed (sdformat's messages), an <include> or mesh URI that cannot be resolved
//! (naming the URI, the model and the search path), an unsupported geometry (heightmap,
//! polyline; use skip_models), unknown_models / skip_models naming no model (listing the
//! models), a world without any collision.
SdfWorld load_sdf_world(const std::filesystem::path& file, const SdfWorldOptions& options = {});

//! Shapes as SDF defines them, centred on their frame's origin (cylinder and capsule axis z).
//! Curved ones are circumscribed polyhedra: they contain the true shape.
TriangleMesh make_cylinder_mesh(double radius_m, double length_m, int segments);
TriangleMesh make_sphere_mesh(double radius_m, int segments);
//! A square side x side in the plane through the origin with the given normal (two triangles).
TriangleMesh make_plane_mesh(const Vec3& normal, double side_x_m, double side_y_m);

}  // namespace omnidwa::io
