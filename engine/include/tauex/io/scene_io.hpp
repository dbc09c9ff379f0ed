#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "tauex/geometry/scene.hpp"
#include "tauex/geometry/volume.hpp"

namespace tauex::io {

/// Builds a validated scene from its JSON description (format: api/schemas/scene.schema.json).
/// Mesh files are resolved against `base_dir`; mesh obstacles must be closed triangle meshes.
/// \throws tauex::Error (invalid_scene) naming the JSON path of the bad field.
geometry::Scene sceneFromJson(const nlohmann::json& j, const std::string& base_dir);

/// Loads a scene file; errors are prefixed with the file name.
geometry::Scene loadScene(const std::string& path);

/// The scene as JSON in the format it is read from (meshes by file name and scale, plus, with
/// include_mesh_data, their triangles under "mesh", vertices in metres with the scale applied,
/// so a browser can draw them without the file).
nlohmann::json sceneToJson(const geometry::Scene& scene, bool include_mesh_data = true);

/// {"workspace_m3", "free_m3", "occupied_m3", "resolution_m"}
nlohmann::json toJson(const geometry::SceneVolumes& volumes);

}  // namespace tauex::io
