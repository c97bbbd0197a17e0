// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "atlas/texture_atlas.h"
#include "dataset/loaded_dive.h"
#include "dataset/triangle_mesh.h"

namespace hullmap {

// The hull model as one self-contained glTF 2.0 binary (.glb) that any glTF
// viewer opens and the Khronos glTF-Validator passes with nothing to report:
// - one node whose translation is the offset of the mesh's local origin
//   (the centre of its bounding box, to the millimetre), so that the
//   vertex positions are small floats and a viewer's single-precision
//   arithmetic keeps the hull's detail wherever the world's origin lies;
// - one triangle primitive with POSITION (min and max given), NORMAL
//   (unit; the mesh's own, else area-weighted face normals), COLOR_0
//   (RGBA bytes, where the mesh has colours) and indices (32-bit once the
//   vertices outnumber 16-bit indices), each in its own 4-byte aligned
//   buffer view of the one binary buffer;
// - a material with KHR_materials_unlit (photographic colour is shown as it
//   is, not lit again by the viewer), double-sided;
// - `extras` in `asset.extras`: what the model is of and how it was made.
// Written atomically; never over an existing file (InputError), and
// InputError for a mesh without faces.
void writeGlb(const std::string& path, const TriangleMesh& mesh, const nlohmann::json& extras);

// The same for a textured mesh: one primitive per atlas page, with
// TEXCOORD_0 and a material whose base colour texture is the page (JPEG
// in the binary buffer, with its mimeType and buffer view, not a data URI;
// linear filtering, mipmapped, clamped), and the faces no view saw in one
// more primitive with their vertex colours.
void writeTexturedGlb(const std::string& path, const TexturedMesh& textured, const nlohmann::json& extras);

// What a model of a dive is of, for its extras: the dive's folder and
// dive.json, but for the list of frames (their count and time span instead).
nlohmann::json diveDescription(const LoadedDive& loaded);

}  // namespace hullmap
