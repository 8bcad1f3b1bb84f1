#include "omnidwa/io/vehicle_io.hpp"

#include <string>

#include "omnidwa/io/yaml_strict.hpp"

namespace omnidwa::io {

VehicleModel load_vehicle(const std::filesystem::path& file, const VehicleSectionsReader& sections) {
  return parse_vehicle_yaml(read_text_file(file), file.string(), sections);
}

VehicleModel parse_vehicle_yaml(std::string_view text, std::string_view source_name, const VehicleSectionsReader& sections) {
  using yaml::StrictMap;
  using yaml::Value;

  const Value root = yaml::parse_document(text, source_name, "vehicle");
  StrictMap top = root.as_map();
  VehicleModel model;

  if (auto v = top.optional("name")) model.name = v->as_string();

  // Present-but-empty `spheres: []` is read so that validate() reports it with its line.
  for (const Value& entry : top.required("spheres").as_seq()) {
    StrictMap s = entry.as_map();
    Sphere sphere;
    sphere.center_B = s.required("center").as_vec3();
    sphere.radius_m = s.required("radius_m").as_double();
    s.finish();
    model.spheres.push_back(sphere);
  }

  model.inflation_m = top.required("inflation_m").as_double();

  if (auto v = top.optional("camera")) {
    StrictMap c = v->as_map();
    model.camera.T_B_C.p_W = c.required("position").as_vec3();
    model.camera.T_B_C.q_W_B = c.required("orientation").as_quat();
    c.finish();
  }

  {
    StrictMap l = top.required("limits").as_map();
    model.limits.velocity_max = l.required("velocity_max").as_array6();
    model.limits.acceleration_max = l.required("acceleration_max").as_array6();
    if (auto t = l.optional("tilt_max_deg")) model.limits.tilt_max_rad = t->as_double() * kPi / 180.0;
    l.finish();
  }

  const std::optional<Value> simulation = top.optional("simulation");  // simulator dynamics
  const std::optional<Value> body = top.optional("body");  // true collision geometry for ground truth
  top.finish();

  yaml::throw_if_problems(root, "vehicle", model.validate());
  if (sections) sections(root, simulation ? &*simulation : nullptr, body ? &*body : nullptr);
  return model;
}

}  // namespace omnidwa::io
