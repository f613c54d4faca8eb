#pragma once
// HTML pieces of the report (report.cpp): escaping, number cells, inline
// images, the overlay strip and the page around the body.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ptv::pipeline::detail {

/// Text with &, <, >, " escaped.
std::string escape(const std::string& text);
/// Standard base64 (RFC 4648, with padding).
std::string base64(const std::string& bytes);
/// <td data-key=KEY data-value=EXACT>shown to `significant` digits</td>; "-" when absent.
std::string number_cell(const std::string& key, std::optional<double> value, int significant);
/// A PNG as <img src="data:image/png;base64,..."> or an SVG file's markup, inline.
std::string inline_image(const std::filesystem::path& file);
/// A few frames of the run's footage with its tracked detections and track
/// tails drawn (pipeline::draw_overlay); what cannot be drawn goes to `warnings`.
std::string overlay_strip(const std::filesystem::path& dir, const nlohmann::json& run, int frames, int tail_frames,
                          std::vector<std::string>& warnings);
/// The whole document: doctype, inline style, title, body.
std::string page(const std::string& title, const std::string& body);

}  // namespace ptv::pipeline::detail
