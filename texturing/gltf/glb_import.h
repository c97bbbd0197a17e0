// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "atlas/texture_atlas.h"

namespace hullmap {

// A hull model read back from its .glb, as glb_export.h writes it.
struct TexturedModel {
  TexturedMesh textured;   // positions in the world frame again (the node's translation added back)
  nlohmann::json extras;   // asset.extras: what the model is of and how it was made
};

// Reads a model that writeTexturedGlb wrote: each textured primitive as a
// page (its JPEG or PNG decoded), the untextured primitive as the faces no
// view saw (their colours not read). The counts of charts and texels are
// not kept in the file and read as 0, the padding as the atlas' default. InputError naming the file: not a
// readable glTF binary, or not laid out as hullmap writes its models (one
// node with a translation; indexed triangles with float POSITION, and
// float TEXCOORD_0 where textured, every value finite; every index in
// range).
TexturedModel readTexturedGlb(const std::string& path);

}  // namespace hullmap
