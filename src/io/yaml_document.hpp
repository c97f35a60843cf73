#pragma once
// Reading the one YAML document of a scene within size limits (docs/scene-format.md, "Limits").
// The text is first run through yaml-cpp's event parser, which builds no nodes: it counts the
// nodes with every alias counted as the node it stands for (so a "billion laughs" document is
// refused after 100000 nodes, not expanded), measures the nesting depth, and stops a stream that
// yaml-cpp 0.7 would turn into endless empty documents (a stray `,` at the top level). Only a
// document within the limits is then loaded into nodes. The scene parser and the planning
// service's file-key check both read their YAML through here.

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <string>

namespace tandem::io_detail {

/// At most this many bytes of scene text. yaml-cpp's scanner may hold some 240 bytes for each
/// byte of text before the first event reaches the limits below (measured on a text of nothing
/// but `[`: 1 MiB takes 250 MB and 1 s), so this is what bounds the parser's memory. The largest
/// scene the other limits allow takes 127 kB as tests/io/scene_limits_test.cpp writes it, about
/// 420 kB with comments as dense as the bundled scenes' (18 bytes a node); 1 MiB is also the
/// service's default limit on a request body.
inline constexpr std::size_t kMaxSceneBytes = std::size_t{1} << 20;

/// At most this many YAML nodes (keys, values, list entries), each alias counted as the nodes of
/// the anchored node it repeats. The largest scene the other limits allow (16 robots of 8 links
/// with geometry, 1000 obstacles, 2 x 256 collision pairs) has 23380; the bundled scenes about
/// 450. The cap also bounds every walk over the document (the service's file-key check expands
/// aliases).
inline constexpr long kMaxYamlNodes = 100000;

/// At most this many nested lists and mappings, aliases counted as expanded. The deepest key of
/// the format, `robots[i].arm.links[k].geometry.origin.xyz_m[j]`, sits 9 levels deep; 64 is
/// also the service's limit on the nesting of a JSON request body.
inline constexpr int kMaxYamlDepth = 64;

/// Throws `<source_name>: (top level): expected a scene of at most 1 MiB, got <bytes> bytes`
/// when `bytes` > kMaxSceneBytes.
void check_scene_size(std::uintmax_t bytes, const std::string& source_name);

/// The single YAML document of `text`, loaded once it is known to keep within kMaxSceneBytes,
/// kMaxYamlNodes and kMaxYamlDepth and to contain no alias inside its own anchor.
/// @throws tandem::Error `<source_name>: <key.path>: expected ..., got ...` for a limit or a
/// document count other than one, and `<source_name>: line L, column C: malformed YAML: ...`.
YAML::Node load_yaml_document(const std::string& text, const std::string& source_name);

}  // namespace tandem::io_detail
